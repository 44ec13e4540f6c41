// Reads the files written by write_sample_files.cpp with @mcap/core, the reference TypeScript
// MCAP library, and checks every value it knows: header, schemas, channels, statistics, chunk
// indexes, every message (validating chunk CRCs), the data section CRC, and that a damaged chunk
// is caught. Exit 0 when everything matches, 1 otherwise.
// Usage: node check_with_mcap_core.mjs DIR
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";
import { open, readFile, writeFile } from "node:fs/promises";
import path from "node:path";

const kMessages = 6000;
const kStartNs = 1765700000000000000n;
const kTopics = ["mwd/raw_sample", "mwd/attitude", "mwd/health"];
const kSchemaOf = ["mwd::idl::RawSample", "mwd::idl::AttitudeSolution", null];

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = zstdDecompress(buffer);
    if (BigInt(out.byteLength) !== size) throw new Error(`zstd: ${out.byteLength} bytes, expected ${size}`);
    return out;
  },
  lz4: (buffer, size) => new Uint8Array(lz4.decompress(buffer, Number(size))),
};

let failures = 0;
function check(condition, what) {
  if (!condition) {
    failures += 1;
    console.error(`FAIL: ${what}`);
  }
}

function expectedPayload(i) {
  const data = new Uint8Array(16 + (i % 100));
  for (let k = 0; k < data.length; k++) data[k] = (i * 31 + k * 7) & 0xff;
  return data;
}

function equalBytes(a, b) {
  if (a.byteLength !== b.byteLength) return false;
  for (let i = 0; i < a.byteLength; i++) if (a[i] !== b[i]) return false;
  return true;
}

async function fileReadable(file) {
  const handle = await open(file, "r");
  const { size } = await handle.stat();
  return {
    handle,
    readable: {
      size: async () => BigInt(size),
      read: async (offset, length) => {
        const buffer = new Uint8Array(Number(length));
        const { bytesRead } = await handle.read(buffer, 0, Number(length), Number(offset));
        if (bytesRead !== Number(length)) throw new Error(`short read at ${offset}`);
        return buffer;
      },
    },
  };
}

async function checkIndexed(file, compression) {
  const { handle, readable } = await fileReadable(file);
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    const name = path.basename(file);
    check(reader.header.library === "mwd", `${name}: library '${reader.header.library}'`);
    check(reader.header.profile === "", `${name}: profile '${reader.header.profile}'`);

    check(reader.schemasById.size === 2, `${name}: ${reader.schemasById.size} schemas`);
    for (const schema of reader.schemasById.values()) {
      check(schema.encoding === "omgidl", `${name}: schema encoding '${schema.encoding}'`);
      check(schema.data.byteLength > 0, `${name}: schema ${schema.name} has no IDL text`);
    }
    check(reader.channelsById.size === 3, `${name}: ${reader.channelsById.size} channels`);
    const channelIndex = new Map();
    for (const channel of reader.channelsById.values()) {
      const idx = kTopics.indexOf(channel.topic);
      check(idx >= 0, `${name}: unexpected topic '${channel.topic}'`);
      channelIndex.set(channel.id, idx);
      check(channel.messageEncoding === "cdr", `${name}: ${channel.topic} encoding ${channel.messageEncoding}`);
      const schema = reader.schemasById.get(channel.schemaId);
      const schemaName = schema ? schema.name : null;
      check(schemaName === kSchemaOf[idx], `${name}: ${channel.topic} schema ${schemaName}`);
      if (idx < 2) {
        check(channel.metadata.get("ros2-types") === "false", `${name}: ${channel.topic} ros2-types`);
        check((channel.metadata.get("qos") ?? "").includes("reliability: true"), `${name}: ${channel.topic} qos`);
      }
      if (idx === 1) {
        check(channel.metadata.get("partitions") === "rig:site1;", `${name}: attitude partitions`);
        check(channel.metadata.get("qos").includes("durability: true"), `${name}: attitude durability`);
      }
    }

    const stats = reader.statistics;
    check(stats !== undefined, `${name}: no statistics`);
    if (stats) {
      check(stats.messageCount === BigInt(kMessages), `${name}: statistics count ${stats.messageCount}`);
      check(stats.messageStartTime === kStartNs, `${name}: start ${stats.messageStartTime}`);
      check(stats.messageEndTime === kStartNs + 1000n * BigInt(kMessages - 1), `${name}: end ${stats.messageEndTime}`);
      check(stats.chunkCount === reader.chunkIndexes.length, `${name}: chunk count ${stats.chunkCount}`);
      for (const [id, count] of stats.channelMessageCounts) {
        check(count === BigInt(kMessages / 3), `${name}: channel ${id} count ${count}`);
      }
    }
    check(reader.chunkIndexes.length > 5, `${name}: only ${reader.chunkIndexes.length} chunks`);
    let previousEnd = 0n;
    for (const ci of reader.chunkIndexes) {
      check(ci.compression === compression, `${name}: chunk compression '${ci.compression}'`);
      check(ci.messageIndexOffsets.size === 3, `${name}: chunk with ${ci.messageIndexOffsets.size} message indexes`);
      check(ci.messageStartTime >= previousEnd, `${name}: chunks out of time order`);
      previousEnd = ci.messageEndTime;
    }

    // Every message, in log-time order, with chunk CRCs validated.
    let i = 0;
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const idx = channelIndex.get(m.channelId);
      if (m.sequence !== i || idx !== i % 3 || m.logTime !== kStartNs + 1000n * BigInt(i) ||
          m.publishTime !== m.logTime - 50n || !equalBytes(m.data, expectedPayload(i))) {
        check(false, `${name}: message ${i} differs (sequence ${m.sequence}, log time ${m.logTime})`);
        break;
      }
      i += 1;
    }
    check(i === kMessages, `${name}: read ${i} messages`);

    // One topic through the message indexes.
    let attitude = 0;
    for await (const m of reader.readMessages({ topics: ["mwd/attitude"], validateCrcs: true })) {
      check(m.sequence % 3 === 1, `${name}: attitude message with sequence ${m.sequence}`);
      attitude += 1;
    }
    check(attitude === kMessages / 3, `${name}: ${attitude} attitude messages`);

    // The data section CRC, computed here over the file's bytes.
    const bytes = await readFile(file);
    const crc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
    check(reader.dataSectionCrc === crc, `${name}: data section CRC ${reader.dataSectionCrc} vs ${crc}`);
    return reader.chunkIndexes;
  } finally {
    await handle.close();
  }
}

async function checkStream(file) {
  const name = path.basename(file);
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  reader.append(await readFile(file));
  const counts = new Map();
  let messages = 0;
  for (let record; (record = reader.nextRecord()); ) {
    counts.set(record.type, (counts.get(record.type) ?? 0) + 1);
    if (record.type === "Message") {
      if (!equalBytes(record.data, expectedPayload(record.sequence))) {
        check(false, `${name}: stream message ${record.sequence} differs`);
      }
      messages += 1;
    }
  }
  check(reader.done(), `${name}: stream reader not done`);
  check(messages === kMessages, `${name}: stream read ${messages} messages`);
  check(counts.get("Header") === 1 && counts.get("Footer") === 1, `${name}: header/footer`);
  check(counts.get("DataEnd") === 1, `${name}: DataEnd`);
  check(counts.get("Statistics") === 1, `${name}: Statistics`);
  check((counts.get("ChunkIndex") ?? 0) > 5, `${name}: ChunkIndex records`);
  check((counts.get("MessageIndex") ?? 0) === 3 * counts.get("ChunkIndex"), `${name}: MessageIndex records`);
}

// A flipped byte in an uncompressed chunk must fail CRC validation: proves the check is live.
async function checkCrcIsValidated(file, chunkIndexes, dir) {
  const bytes = new Uint8Array(await readFile(file));
  const chunk = chunkIndexes[1];
  const at = Number(chunk.chunkStartOffset + chunk.chunkLength) - 10;
  bytes[at] ^= 0x40;
  const damaged = path.join(dir, "damaged_none.mcap");
  await writeFile(damaged, bytes);
  const { handle, readable } = await fileReadable(damaged);
  let caught = false;
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    for await (const m of reader.readMessages({ validateCrcs: true })) void m;
  } catch (e) {
    caught = /crc/i.test(String(e));
  } finally {
    await handle.close();
  }
  check(caught, "damaged chunk passed CRC validation");
}

const dir = process.argv[2];
if (!dir) {
  console.error("usage: node check_with_mcap_core.mjs DIR");
  process.exit(2);
}
for (const [compression, file] of [["zstd", "sample_zstd.mcap"], ["lz4", "sample_lz4.mcap"], ["", "sample_none.mcap"]]) {
  const full = path.join(dir, file);
  try {
    const chunkIndexes = await checkIndexed(full, compression);
    await checkStream(full);
    if (compression === "") await checkCrcIsValidated(full, chunkIndexes, dir);
    console.log(`${file}: checked with @mcap/core (${chunkIndexes.length} chunks)`);
  } catch (e) {
    check(false, `${file}: ${e.stack ?? e}`);
  }
}
if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log("all interop checks passed");
