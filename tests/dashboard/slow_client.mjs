// Two Foxglove clients on the raw-sample json channel (the busiest): one stops reading (its
// socket paused), one keeps reading. Prints one JSON line: whether the server closed the
// stalled one, and how many messages the reader got before and after that.
// Usage: node slow_client.mjs HOST:PORT SECONDS
import WebSocket from "ws";

const [hostPort, secondsText] = process.argv.slice(2);
const seconds = Number(secondsText);
const url = `ws://${hostPort}/foxglove`;
const fail = (message) => { console.error(`slow_client: ${message}`); process.exit(1); };

function subscriber(onBinary) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
    ws.on("error", () => {});
    ws.on("message", (data, binary) => {
      if (binary) { onBinary(); return; }
      const m = JSON.parse(data.toString());
      if (m.op !== "advertise") return;
      const channel = m.channels.find((c) => c.topic === "mwd/raw_sample" && c.encoding === "json");
      if (!channel) reject(new Error("no raw_sample json channel"));
      ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: channel.id }] }));
      resolve(ws);
    });
    ws.once("unexpected-response", (req, res) => reject(new Error(`HTTP ${res.statusCode}`)));
  });
}

let readerCount = 0, readerAtClose = null;
const reader = await subscriber(() => { readerCount += 1; });
let stalledGot = 0;
const stalled = await subscriber(() => { stalledGot += 1; });
let stalledClosedAfterS = null;
const t0 = Date.now();
stalled.on("close", () => { stalledClosedAfterS = (Date.now() - t0) / 1000; readerAtClose = readerCount; });
// Stop reading: the socket is paused, the kernel buffers fill, the server sees no progress.
stalled._socket.pause();
await new Promise((r) => setTimeout(r, seconds * 1000));
const result = {
  stalled_closed: stalledClosedAfterS !== null,
  stalled_closed_after_s: stalledClosedAfterS,
  reader_messages: readerCount,
  reader_messages_after_close: readerAtClose === null ? null : readerCount - readerAtClose,
  reader_open: reader.readyState === WebSocket.OPEN,
  stats: await fetch(`http://${hostPort}/api/stats`).then((r) => r.json()),
};
console.log(JSON.stringify(result));
process.exit(0);
