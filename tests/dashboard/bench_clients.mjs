// Load clients for the dashboard bench: N page clients on /ws (reading everything) and F
// Foxglove clients subscribed to the attitude cdr channel, for S seconds. Prints one JSON line
// with what they received. Usage: node bench_clients.mjs HOST:PORT N F SECONDS
import WebSocket from "ws";

const [hostPort, pageText, foxText, secondsText] = process.argv.slice(2);
const pages = Number(pageText), foxes = Number(foxText), seconds = Number(secondsText);
const counts = { page_messages: 0, page_bytes: 0, page_attitude_items: 0, foxglove_messages: 0, closed: 0 };
const sockets = [];
for (let i = 0; i < pages; ++i) {
  const ws = new WebSocket(`ws://${hostPort}/ws`);
  ws.on("message", (data) => {
    counts.page_messages += 1;
    counts.page_bytes += data.length;
    const m = JSON.parse(data.toString());
    if (m.type === "attitudes") counts.page_attitude_items += m.items.length;
  });
  ws.on("close", () => { counts.closed += 1; });
  ws.on("error", () => {});
  sockets.push(ws);
}
for (let i = 0; i < foxes; ++i) {
  const ws = new WebSocket(`ws://${hostPort}/foxglove`, ["foxglove.websocket.v1"]);
  ws.on("message", (data, binary) => {
    if (binary) { counts.foxglove_messages += 1; return; }
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    const c = m.channels.find((ch) => ch.topic === "mwd/attitude" && ch.encoding === "cdr");
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: c.id }] }));
  });
  ws.on("close", () => { counts.closed += 1; });
  ws.on("error", () => {});
  sockets.push(ws);
}
await new Promise((r) => setTimeout(r, seconds * 1000));
for (const ws of sockets) ws.terminate();
console.log(JSON.stringify(counts));
process.exit(0);
