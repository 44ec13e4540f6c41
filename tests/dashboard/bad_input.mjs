// Bad input against a running mwd-dashboard, each case answered or refused, never a crash:
// a malformed Foxglove message, an unknown channel id, a 10 MB frame, 500 connections at once.
// Prints one JSON line of what happened. Usage: node bad_input.mjs HOST:PORT
import WebSocket from "ws";

const [hostPort] = process.argv.slice(2);
const foxglove = `ws://${hostPort}/foxglove`;
const result = {};
const fail = (message) => { console.error(`bad_input: ${message}`); process.exit(1); };
setTimeout(() => fail("timed out"), 150000);

function open(url, protocols) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, protocols);
    ws.once("open", () => resolve(ws));
    ws.once("unexpected-response", (req, res) => reject(new Error(`HTTP ${res.statusCode}`)));
    ws.once("error", reject);
  });
}
function nextStatus(ws) {
  return new Promise((resolve) => {
    const on = (data, binary) => {
      if (binary) return;
      const m = JSON.parse(data.toString());
      if (m.op === "status") { ws.off("message", on); resolve(m); }
    };
    ws.on("message", on);
  });
}

const t0 = Date.now();
const step = (what) => console.error(`bad_input: ${((Date.now() - t0) / 1000).toFixed(1)} s: ${what}`);

// 1. Malformed text, then an unknown channel id: a status error each, the connection stays.
{
  step("malformed messages");
  const ws = await open(foxglove, ["foxglove.websocket.v1"]);
  let status = nextStatus(ws);
  ws.send("{this is not json");
  result.malformed = await status;
  status = nextStatus(ws);
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999 }] }));
  result.unknown_channel = await status;
  status = nextStatus(ws);
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: -4, channelId: "x" }] }));
  result.bad_field = await status;
  result.still_open_after_bad_messages = ws.readyState === WebSocket.OPEN;
  ws.close();
}

// 2. A 10 MB frame: the server closes with 1009 (message too big).
{
  step("10 MB frame");
  const ws = await open(foxglove, ["foxglove.websocket.v1"]);
  const closed = new Promise((resolve) => ws.once("close", (code, reason) => resolve({ code, reason: reason.toString() })));
  ws.on("error", () => {});
  ws.send(Buffer.alloc(10 * 1024 * 1024, 0x7b));
  result.big_frame = await closed;
}

// 3. 500 connections at once: some served, the rest refused with HTTP 503.
// (First the earlier clients are gone, so the server counts only these.)
step("500 connections");
for (let i = 0; i < 100; ++i) {
  const s = await fetch(`http://${hostPort}/api/stats`).then((r) => r.json());
  if (s.page_clients + s.foxglove_clients === 0) break;
  await new Promise((r) => setTimeout(r, 100));
}
{
  const attempts = [];
  for (let i = 0; i < 500; ++i) {
    attempts.push(open(`ws://${hostPort}/ws`).then((ws) => ({ ok: true, ws }), (e) => ({ ok: false, why: e.message })));
  }
  const outcomes = await Promise.all(attempts);
  result.connections = {
    opened: outcomes.filter((o) => o.ok).length,
    refused_503: outcomes.filter((o) => !o.ok && o.why === "HTTP 503").length,
    other: [...new Set(outcomes.filter((o) => !o.ok && o.why !== "HTTP 503").map((o) => o.why))],
  };
  for (const o of outcomes) if (o.ok) o.ws.terminate();
}

step("after");
// 4. Afterwards the service still serves: a new Foxglove client gets serverInfo.
await new Promise((r) => setTimeout(r, 500));
{
  // The listener is in place before the handshake ends: serverInfo may come in the same read.
  const ws = new WebSocket(foxglove, ["foxglove.websocket.v1"]);
  result.after = await new Promise((resolve, reject) => {
    ws.once("message", (d) => resolve(JSON.parse(d.toString()).op));
    ws.once("error", reject);
  });
  ws.close();
}
step("stats");
const stats = await fetch(`http://${hostPort}/api/stats`).then((r) => r.json());
result.stats = stats;
console.log(JSON.stringify(result));
process.exit(0);
