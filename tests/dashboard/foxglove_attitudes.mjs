// Connects to mwd-dashboard as Foxglove's own client library does, subscribes the attitude
// topic's cdr and json channels, decodes the cdr messages with Foxglove's OMG IDL decoder
// (the advertised IDL as the schema) and prints each attitude as one JSON line:
//   {"encoding":"cdr"|"json", "attitude":{...IDL field names...}}
// Usage: node foxglove_attitudes.mjs WS_URL COUNT_PER_ENCODING [TOOL]: only that tool's attitudes
// are counted and printed. Exit 1 with a message on error.
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [url, countText, onlyTool] = process.argv.slice(2);
const wanted = Number(countText);
const fail = (message) => { console.error(`foxglove_attitudes: ${message}`); process.exit(1); };
setTimeout(() => fail("timed out"), 30000);

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const readers = new Map();  // subscription id -> { encoding, decode }
const got = { cdr: 0, json: 0 };
let serverName = null;

client.on("serverInfo", (info) => { serverName = info.name; });
client.on("error", (e) => fail(`socket error: ${e}`));
client.on("status", (s) => { if (s.level === 2) fail(`server status error: ${s.message}`); });
client.on("advertise", (channels) => {
  const topics = new Set(channels.map((c) => `${c.topic} ${c.encoding}`));
  console.log(JSON.stringify({ server: serverName, channels: [...topics].sort() }));
  for (const c of channels) {
    if (c.topic !== "mwd/attitude") continue;
    if (c.encoding === "cdr") {
      if (c.schemaEncoding !== "omgidl") fail(`cdr channel schema encoding ${c.schemaEncoding}`);
      const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
      readers.set(client.subscribe(c.id), { encoding: "cdr", decode: (view) => reader.readMessage(view) });
    } else if (c.encoding === "json") {
      const text = new TextDecoder();
      readers.set(client.subscribe(c.id), { encoding: "json", decode: (view) => JSON.parse(text.decode(view)) });
    }
  }
  if (readers.size !== 2) fail(`expected a cdr and a json attitude channel, found ${readers.size}`);
});
client.on("message", ({ subscriptionId, data }) => {
  const r = readers.get(subscriptionId);
  if (!r) fail(`message for unknown subscription ${subscriptionId}`);
  if (got[r.encoding] >= wanted) return;
  const attitude = r.decode(data);
  if (onlyTool && attitude.tool_id !== onlyTool) return;
  // BigInt (64-bit fields) printed as a number string JSON can carry.
  console.log(JSON.stringify({ encoding: r.encoding, attitude }, (k, v) => (typeof v === "bigint" ? Number(v) : v)));
  got[r.encoding] += 1;
  if (got.cdr >= wanted && got.json >= wanted) { client.close(); process.exit(0); }
});
