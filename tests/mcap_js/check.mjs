// Reads a CLRVis capture with another MCAP implementation (npm @mcap/core), twice: indexed
// (summary, chunk and message indexes, statistics) and streamed record by record with CRCs
// checked, and compares both with what the capture should hold.
//   node check.mjs FILE.mcap EXPECTED.json
// EXPECTED.json: {"schemas": {"name": "encoding"} (at least these), "channels": {"topic":
//                 message count} (every message is on one of these), "message_encoding":
//                 "cdr"}. Exit 0 if all agree; else 1 with the reason.
import { readFileSync } from 'node:fs';

import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { decompress } from 'fzstd';
import lz4js from 'lz4js';

const [file, expectedFile] = process.argv.slice(2);
if (!file || !expectedFile) {
  console.error('usage: node check.mjs FILE.mcap EXPECTED.json');
  process.exit(2);
}
const expected = JSON.parse(readFileSync(expectedFile, 'utf8'));
const bytes = new Uint8Array(readFileSync(file));
const decompressHandlers = {
  zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
  lz4: (buffer, size) => Uint8Array.from(lz4js.decompress(buffer, Number(size))),
};
const failures = [];
const expect = (ok, what) => ok || failures.push(what);

// indexed
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const topicOf = new Map();
for (const channel of indexed.channelsById.values()) {
  topicOf.set(channel.id, channel.topic);
  const schema = indexed.schemasById.get(channel.schemaId);
  expect(schema !== undefined, `channel ${channel.topic} has a schema`);
  expect(channel.messageEncoding === expected.message_encoding,
    `channel ${channel.topic} is ${channel.messageEncoding}`);
  if (schema) {
    expect(!(schema.name in expected.schemas) || expected.schemas[schema.name] === schema.encoding,
      `schema ${schema.name} is ${schema.encoding}`);
    expect(schema.data.length > 0, `schema ${schema.name} has its text`);
  }
}
const names = new Set([...indexed.schemasById.values()].map((s) => s.name));
for (const name of Object.keys(expected.schemas)) expect(names.has(name), `a schema ${name}`);
const counts = {};
let last = -1n;
for await (const message of indexed.readMessages()) {
  const topic = topicOf.get(message.channelId);
  counts[topic] = (counts[topic] ?? 0) + 1;
  expect(message.logTime >= last, 'messages come in log-time order');
  last = message.logTime;
}
for (const [topic, n] of Object.entries(expected.channels)) {
  expect(counts[topic] === n, `${topic}: ${counts[topic] ?? 0} messages, expected ${n}`);
}
const stats = indexed.statistics;
const total = Object.values(expected.channels).reduce((a, b) => a + b, 0);
expect(stats !== undefined && Number(stats.messageCount) === total,
  `statistics count ${stats?.messageCount} messages, expected ${total}`);

// streamed, every CRC checked
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
let streamed = 0;
let footer = false;
for (let record; (record = stream.nextRecord());) {
  if (record.type === 'Message') streamed += 1;
  if (record.type === 'Footer') footer = true;
}
expect(footer && stream.done(), 'the stream reader reaches the footer');
expect(streamed === total, `the stream reader sees ${streamed} messages, expected ${total}`);

if (failures.length > 0) {
  for (const f of failures) console.error(`check.mjs: ${f}`);
  process.exit(1);
}
console.log(`check.mjs: ${file}: ${indexed.channelsById.size} channels, ${total} messages, ` +
  `${indexed.chunkIndexes.length} chunks: read alike by @mcap/core's indexed and stream readers`);
