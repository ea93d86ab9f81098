// Reads a trellis signals.mcap with the official MCAP library (@mcap/core, not written by this project) and
// compares every message with signals.csv. Usage: node read_mcap.mjs DIR/signals.mcap DIR/signals.csv [MIN_CHUNKS]
//
// Checked: the stream reader parses every record with chunk CRCs validated; the indexed reader (summary CRC
// validated by @mcap/core) finds the same messages through the chunk and message indexes; the data section CRC
// (computed here with @foxglove/crc, @mcap/core's own CRC) matches Data End; the Statistics record counts them;
// each channel's messages are the CSV rows in order, every value equal as a double (null for a non-finite CSV
// value), t equal to the time column and log time to round(t * 1e9) ns. Exit 0 only when all of it holds.

import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { readFileSync } from "node:fs";

const [mcapPath, csvPath, minChunksArg] = process.argv.slice(2);
const minChunks = Number(minChunksArg ?? 1);
if (!mcapPath || !csvPath) {
  console.error("usage: node read_mcap.mjs FILE.mcap signals.csv");
  process.exit(2);
}

let failures = 0;
function check(condition, message) {
  if (!condition) {
    failures += 1;
    if (failures <= 20) console.error(`mismatch: ${message}`);
  }
}

const bytes = new Uint8Array(readFileSync(mcapPath));
const decoder = new TextDecoder();

// The whole file through the stream reader.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const streamed = { schemas: new Map(), channels: new Map(), messages: [], dataEnd: undefined, footer: undefined };
let dataEndOffset = -1;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Schema") streamed.schemas.set(record.id, record);
  if (record.type === "Channel") streamed.channels.set(record.id, record);
  if (record.type === "Message") streamed.messages.push(record);
  if (record.type === "DataEnd") {
    streamed.dataEnd = record;
    dataEndOffset = bytes.length - stream.bytesRemaining();
  }
  if (record.type === "Footer") streamed.footer = record;
}
check(stream.done(), "the stream reader did not reach the trailing magic");
check(streamed.dataEnd !== undefined && streamed.footer !== undefined, "no Data End or Footer record");

// The same file through the indexed reader.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable });
const indexedMessages = [];
for await (const message of indexed.readMessages()) indexedMessages.push(message);
check(indexed.chunkIndexes.length >= minChunks, `${indexed.chunkIndexes.length} chunks, expected at least ${minChunks}`);
check(indexedMessages.length === streamed.messages.length,
      `indexed reader found ${indexedMessages.length} messages, stream reader ${streamed.messages.length}`);
check(indexed.statistics !== undefined && indexed.statistics.messageCount === BigInt(streamed.messages.length),
      "Statistics message count");

// The data section CRC: every byte before the Data End record (its opcode, length and CRC are the last 13 bytes
// the stream reader consumed for it).
const dataEndStart = dataEndOffset - (1 + 8 + 4);
check(crc32(bytes.subarray(0, dataEndStart)) === indexed.dataSectionCrc, "data section CRC");

// signals.csv: a header and rows of numbers.
const lines = readFileSync(csvPath, "utf8").trim().split("\n");
const header = lines[0].split(",");
const rows = lines.slice(1).map((line) => line.split(","));
const columnIndex = new Map(header.map((name, i) => [name, i]));

const byChannel = new Map();
for (const message of streamed.messages) {
  if (!byChannel.has(message.channelId)) byChannel.set(message.channelId, []);
  byChannel.get(message.channelId).push(message);
}
const csvNumber = (text) => Number(text === "inf" ? "Infinity" : text === "-inf" ? "-Infinity" : text);

let values = 0;
for (const [id, channel] of streamed.channels) {
  const schema = streamed.schemas.get(channel.schemaId);
  check(schema !== undefined && schema.encoding === "jsonschema", `channel ${channel.topic}: jsonschema schema`);
  check(channel.messageEncoding === "json", `channel ${channel.topic}: json messages`);
  JSON.parse(decoder.decode(schema.data));  // throws on a schema that is not JSON
  const columns = channel.metadata.get("columns").split(",");
  const messages = byChannel.get(id) ?? [];
  check(messages.length === rows.length, `${channel.topic}: ${messages.length} messages for ${rows.length} rows`);
  for (let r = 0; r < Math.min(messages.length, rows.length); r++) {
    const message = messages[r];
    const body = JSON.parse(decoder.decode(message.data));
    const t = csvNumber(rows[r][0]);
    check(body.t === t, `${channel.topic} row ${r}: t ${body.t} vs ${rows[r][0]}`);
    check(message.logTime === BigInt(Math.round(t * 1e9)), `${channel.topic} row ${r}: log time ${message.logTime}`);
    check(message.sequence === r, `${channel.topic} row ${r}: sequence ${message.sequence}`);
    check(body.value.length === columns.length, `${channel.topic} row ${r}: ${body.value.length} values`);
    columns.forEach((column, i) => {
      const expected = csvNumber(rows[r][columnIndex.get(column)]);
      const got = body.value[i];
      const same = Number.isFinite(expected) ? got === expected : got === null;
      check(same, `${channel.topic} row ${r} ${column}: ${got} vs ${rows[r][columnIndex.get(column)]}`);
      values += 1;
    });
  }
}
check(values === rows.length * (header.length - 1), `${values} values read for ${rows.length} x ${header.length - 1} in the CSV`);

if (failures > 0) {
  console.error(`${failures} mismatches`);
  process.exit(1);
}
console.log(`${mcapPath}: ${streamed.messages.length} messages on ${streamed.channels.size} channels in ` +
            `${indexed.chunkIndexes.length} chunks, ${values} values identical to signals.csv (${rows.length} rows)`);
