// trellis_dds: the Cyclone DDS transport of trellis (ROS 2 wire conventions). See docs/dds.md.
#pragma once

#include "io/dds/config.h"
#include "io/dds/endpoint.h"
#include "io/dds/error.h"
#include "io/dds/messages.h"
#include "io/dds/participant.h"
#include "io/dds/qos.h"
