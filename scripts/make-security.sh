#!/usr/bin/env bash
# Makes the DDS Security files of a trellis deployment with openssl only (docs/security.md):
#   a project CA (one key that is both the identity CA and the permissions CA), an identity (EC P-256 key and a
#   certificate signed by the CA) for each process, a governance document and one permissions document per
#   identity, each signed by the CA as S/MIME (openssl smime -sign), laid out like an SROS2 keystore:
#
#   DIR/private/ca.key.pem                     the CA's key: keep it off the robot
#   DIR/public/ca.cert.pem                     the CA's certificate (identity_ca and permissions_ca)
#   DIR/enclaves/governance.{xml,p7s}
#   DIR/enclaves/<identity>/{cert.pem,key.pem,identity_ca.cert.pem,permissions_ca.cert.pem,governance.p7s,
#                            permissions.xml,permissions.p7s}
#
# Identities: robot (the controller), operator (the operator station), base (the Husky's driver or sim_robot);
# --bench adds `bench` for trellis_dds_latency_bench. Idempotent: an existing CA and existing identities whose
# certificates still verify against it are kept; documents are re-signed only when their text changed or their
# signature no longer verifies.
#
#   scripts/make-security.sh [--domains MIN-MAX] [--days N] [--bench] DIR
set -euo pipefail

usage() {
  echo "usage: $0 [--domains MIN-MAX] [--days N] [--bench] DIR" >&2
  echo "  DIR: the keystore folder (created; must be outside the repository)" >&2
  echo "  --domains: DDS domain ids the documents cover (default 0-230, the largest range the documents allow)" >&2
  echo "  --days: validity of new certificates and of the permissions (default 3650)" >&2
  exit 2
}

domain_min=0
domain_max=230
days=3650
bench=0
dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --domains)
      [ $# -ge 2 ] || usage
      if [[ ! "$2" =~ ^([0-9]{1,3})-([0-9]{1,3})$ ]]; then echo "$0: --domains '$2' is not MIN-MAX" >&2; exit 2; fi
      domain_min=$((10#${BASH_REMATCH[1]}))
      domain_max=$((10#${BASH_REMATCH[2]}))
      if [ "$domain_min" -gt "$domain_max" ] || [ "$domain_max" -gt 230 ]; then
        echo "$0: --domains '$2' must satisfy 0 <= MIN <= MAX <= 230 (DDS Security documents stop at 230)" >&2
        exit 2
      fi
      shift 2
      ;;
    --days)
      [ $# -ge 2 ] || usage
      if [[ ! "$2" =~ ^[0-9]{1,5}$ ]] || [ "$((10#$2))" -lt 1 ]; then
        echo "$0: --days '$2' is not a whole number of days in [1, 99999]" >&2
        exit 2
      fi
      days=$((10#$2))
      shift 2
      ;;
    --bench) bench=1; shift ;;
    -h | --help) usage ;;
    -*) echo "$0: unknown option '$1'" >&2; usage ;;
    *)
      [ -z "$dir" ] || usage
      dir="$1"
      shift
      ;;
  esac
done
[ -n "$dir" ] || usage
command -v openssl >/dev/null || { echo "$0: openssl not found (scripts/setup-deps.sh installs it)" >&2; exit 1; }

# Never write into the repository: keys do not belong in git.
repo="$(cd "$(dirname "$0")/.." && pwd -P)"
dir="$(realpath -m -- "$dir")"
case "$dir/" in
  "$repo"/*) echo "$0: '$dir' is inside the repository ($repo): choose a folder outside it" >&2; exit 2 ;;
esac
[ ! -e "$dir" ] || [ -d "$dir" ] || { echo "$0: '$dir' exists and is not a folder" >&2; exit 2; }
umask 077
mkdir -p "$dir/private" "$dir/public" "$dir/enclaves"

ca_key="$dir/private/ca.key.pem"
ca_cert="$dir/public/ca.cert.pem"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The CA: kept when both files exist and the certificate belongs to the key.
ca_matches_key() {
  [ -s "$ca_key" ] && [ -s "$ca_cert" ] || return 1
  [ "$(openssl pkey -in "$ca_key" -pubout 2>/dev/null)" = "$(openssl x509 -in "$ca_cert" -noout -pubkey 2>/dev/null)" ]
}
if ! ca_matches_key; then
  if [ -e "$ca_key" ] || [ -e "$ca_cert" ]; then
    echo "$0: $ca_key and $ca_cert exist but do not belong together; move them away to make a new CA" >&2
    exit 1
  fi
  openssl ecparam -name prime256v1 -genkey -noout -out "$tmp/ca.key.pem"
  openssl req -new -x509 -sha256 -days "$days" -key "$tmp/ca.key.pem" -subj "/O=trellis/CN=trellis CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$tmp/ca.cert.pem"
  mv "$tmp/ca.key.pem" "$ca_key"
  mv "$tmp/ca.cert.pem" "$ca_cert"
  echo "make-security: new CA $ca_cert"
fi

# Signs $1 (XML) into $2 (S/MIME), unless $2 already holds a valid CA signature of exactly that text.
sign_document() {
  local xml="$1" p7s="$2"
  if [ -s "$p7s" ] &&
    openssl smime -verify -text -in "$p7s" -CAfile "$ca_cert" -out "$tmp/verified" >/dev/null 2>&1 &&
    cmp -s <(tr -d '\r' <"$tmp/verified") "$xml"; then
    return 0
  fi
  openssl smime -sign -text -in "$xml" -signer "$ca_cert" -inkey "$ca_key" -out "$tmp/signed.p7s"
  mv "$tmp/signed.p7s" "$p7s"
  echo "make-security: signed $p7s"
}

# Writes $2 to file $1 only when the text differs (keeps timestamps and signatures of unchanged documents).
write_if_changed() {
  local file="$1" text="$2"
  printf '%s\n' "$text" >"$tmp/text"
  cmp -s "$tmp/text" "$file" 2>/dev/null || cp "$tmp/text" "$file"
}

domains_xml="<domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>"

# Governance: no unauthenticated participant, join access control, discovery and liveliness encrypted; the
# command topics (stick, velocity command, stick feedback) encrypted, every other topic signed; read and write
# access control on every topic (the permissions decide). The first matching rule wins.
topic_rule() {  # expression, data protection
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}
governance="$(cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains_xml
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule rt/joy ENCRYPT)
$(topic_rule rt/cmd_vel ENCRYPT)
$(topic_rule rt/cmd_vel_stamped ENCRYPT)
$(topic_rule rt/trellis/force_feedback ENCRYPT)
$(topic_rule 'rt/trellis_bench/*' ENCRYPT)
$(topic_rule '*' SIGN)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
)"
write_if_changed "$dir/enclaves/governance.xml" "$governance"
sign_document "$dir/enclaves/governance.xml" "$dir/enclaves/governance.p7s"

# The topics each identity may publish and subscribe (DDS names). ros_discovery_info is ROS 2's node graph.
# robot: the controller; reads the stick, the pose (PoseStamped or the ROS 2 sensor topics) and the obstacles.
robot_pub="rt/cmd_vel rt/cmd_vel_stamped rt/trellis/force_feedback rt/trellis/telemetry ros_discovery_info"
robot_sub="rt/joy rt/pose rt/odom rt/imu/data rt/gps/fix rt/fix rt/odometry/filtered rt/tf rt/tf_static rt/clock rt/obstacles ros_discovery_info"
# operator: writes the stick; reads the stick's feedback, the telemetry and the robot's pose.
operator_pub="rt/joy ros_discovery_info"
operator_sub="rt/trellis/force_feedback rt/trellis/telemetry rt/pose ros_discovery_info"
# base: reads the velocity command (only the robot may write it); writes what sim_robot writes: pose, obstacles.
base_pub="rt/pose rt/obstacles ros_discovery_info"
base_sub="rt/cmd_vel rt/cmd_vel_stamped ros_discovery_info"
bench_pub="rt/trellis_bench/ping rt/trellis_bench/pong rt/trellis_bench/joy rt/trellis_bench/cmd_vel"
bench_sub="$bench_pub"

topics_xml() {
  local t
  for t in $1; do printf '<topic>%s</topic>' "$t"; done
}

# The identity's key and certificate: kept when the certificate still verifies against the CA and matches the key.
make_identity() {
  local name="$1" out="$dir/enclaves/$1"
  mkdir -p "$out"
  if [ -s "$out/key.pem" ] && [ -s "$out/cert.pem" ] &&
    openssl verify -CAfile "$ca_cert" "$out/cert.pem" >/dev/null 2>&1 &&
    [ "$(openssl pkey -in "$out/key.pem" -pubout 2>/dev/null)" = "$(openssl x509 -in "$out/cert.pem" -noout -pubkey)" ]; then
    return 0
  fi
  openssl ecparam -name prime256v1 -genkey -noout -out "$tmp/key.pem"
  openssl req -new -sha256 -key "$tmp/key.pem" -subj "/O=trellis/CN=$name" -out "$tmp/req.pem"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$tmp/ext"
  openssl x509 -req -sha256 -days "$days" -in "$tmp/req.pem" -CA "$ca_cert" -CAkey "$ca_key" \
    -set_serial "0x$(openssl rand -hex 16)" -extfile "$tmp/ext" -out "$tmp/cert.pem" 2>"$tmp/err" ||
    { cat "$tmp/err" >&2; echo "$0: signing the certificate of '$name' failed" >&2; exit 1; }
  mv "$tmp/key.pem" "$out/key.pem"
  mv "$tmp/cert.pem" "$out/cert.pem"
  echo "make-security: new identity $out/cert.pem"
}

make_enclave() {
  local name="$1" pub="$2" sub="$3" out="$dir/enclaves/$1"
  make_identity "$name"
  cp "$ca_cert" "$out/identity_ca.cert.pem"
  cp "$ca_cert" "$out/permissions_ca.cert.pem"
  cp "$dir/enclaves/governance.p7s" "$out/governance.p7s"
  # The grant's validity: from the certificate's start to its end, in the documents' UTC format.
  local from to
  from="$(date -u -d "$(openssl x509 -in "$out/cert.pem" -noout -startdate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)"
  to="$(date -u -d "$(openssl x509 -in "$out/cert.pem" -noout -enddate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)"
  local permissions
  permissions="$(cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=trellis</subject_name>
      <validity><not_before>$from</not_before><not_after>$to</not_after></validity>
      <allow_rule>
        $domains_xml
        <publish><topics>$(topics_xml "$pub")</topics></publish>
        <subscribe><topics>$(topics_xml "$sub")</topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
)"
  write_if_changed "$out/permissions.xml" "$permissions"
  sign_document "$out/permissions.xml" "$out/permissions.p7s"
}

make_enclave robot "$robot_pub" "$robot_sub"
make_enclave operator "$operator_pub" "$operator_sub"
make_enclave base "$base_pub" "$base_sub"
if [ "$bench" -eq 1 ]; then make_enclave bench "$bench_pub" "$bench_sub"; fi
echo "make-security: keystore ready in $dir"
