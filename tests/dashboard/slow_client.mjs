// Two Foxglove clients: one reads a raw-sample channel; the other, on the raw-sample and attitude
// channels (a bare TCP socket that did the WebSocket handshake and subscribed) never reads again.
// Prints one JSON line: when the server dropped the stalled one, whether its connection was
// closed, and how many messages the reader got in all and after the drop. Usage: node slow_client.mjs HOST:PORT SECONDS
import net from "net";
import crypto from "crypto";
import WebSocket from "ws";

const [hostPort, secondsText] = process.argv.slice(2);
const seconds = Number(secondsText);
const [host, port] = hostPort.split(":");
const fail = (message) => { console.error(`slow_client: ${message}`); process.exit(1); };

// The reader: Foxglove's protocol with the ws package; it learns the channel id.
let readerCount = 0;
const reader = new WebSocket(`ws://${hostPort}/foxglove`, ["foxglove.websocket.v1"]);
reader.on("error", (e) => fail(`reader: ${e.message}`));
const channelIds = await new Promise((resolve) => {
  reader.on("message", (data, binary) => {
    if (binary) { readerCount += 1; return; }
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    const ids = m.channels.filter((c) => c.topic === "mwd/raw_sample" || c.topic === "mwd/attitude").map((c) => c.id);
    if (ids.length !== 4) fail("expected raw_sample and attitude channels, cdr and json");
    reader.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: ids[0] }] }));
    resolve(ids);
  });
});

// A client frame: FIN + text, masked as RFC 6455 requires of clients.
function textFrame(text) {
  const payload = Buffer.from(text);
  const mask = crypto.randomBytes(4);
  const header = payload.length < 126 ? Buffer.from([0x81, 0x80 | payload.length])
                                      : Buffer.from([0x81, 0x80 | 126, payload.length >> 8, payload.length & 0xff]);
  const masked = Buffer.from(payload.map((b, i) => b ^ mask[i % 4]));
  return Buffer.concat([header, mask, masked]);
}

// The stalled client: handshake, subscribe, then it reads nothing more.
const stalled = net.connect(Number(port), host);
let handshake = "";
let readerAtClose = null, t0 = null;
stalled.on("error", () => {});
stalled.write(`GET /foxglove HTTP/1.1\r\nHost: ${hostPort}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
  `Sec-WebSocket-Key: ${crypto.randomBytes(16).toString("base64")}\r\nSec-WebSocket-Version: 13\r\n` +
  `Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n`);
await new Promise((resolve) => {
  const onData = (chunk) => {
    handshake += chunk.toString("latin1");
    if (!handshake.includes("\r\n\r\n")) return;
    stalled.off("data", onData);
    stalled.pause();  // no listener, paused: Node stops reading the socket once its buffer is full
    resolve();
  };
  stalled.on("data", onData);
});
if (!handshake.startsWith("HTTP/1.1 101")) fail(`handshake: ${handshake.split("\r\n")[0]}`);
stalled.write(textFrame(JSON.stringify({ op: "subscribe", subscriptions: channelIds.map((channelId, id) => ({ id, channelId })) })));
t0 = Date.now();

// The server's own count says when it dropped the stalled client (a socket that reads nothing
// does not see its end until it reads again).
const stats = () => fetch(`http://${hostPort}/api/stats`).then((r) => r.json());
let droppedAfterS = null;
while ((Date.now() - t0) / 1000 < seconds) {
  await new Promise((r) => setTimeout(r, 200));
  if (droppedAfterS === null && (await stats()).clients_dropped >= 1) {
    droppedAfterS = (Date.now() - t0) / 1000;
    readerAtClose = readerCount;
  }
}
// Reading again, the stalled client finds its connection closed by the server.
const closedByServer = await new Promise((resolve) => {
  stalled.on("close", () => resolve(true));
  stalled.on("data", () => {});
  stalled.resume();
  setTimeout(() => resolve(false), 10000);
});
const result = {
  stalled_dropped: droppedAfterS !== null,
  stalled_dropped_after_s: droppedAfterS,
  stalled_closed: closedByServer,
  reader_messages: readerCount,
  reader_messages_after_drop: droppedAfterS === null ? null : readerCount - readerAtClose,
  reader_open: reader.readyState === WebSocket.OPEN,
  stats: await stats(),
};
console.log(JSON.stringify(result));
process.exit(0);
