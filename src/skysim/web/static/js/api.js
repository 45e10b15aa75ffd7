// The ground station's only link to the server: the documented REST API and one WebSocket.

export async function call(method, path, body) {
  const response = await fetch(path, {
    method,
    headers: body === undefined ? {} : { "Content-Type": "application/json" },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const data = await response.json().catch(() => ({ error: response.statusText }));
  if (!response.ok) throw new Error(data.error || `HTTP ${response.status}`);
  return data;
}

// Open /api/stream and pass every frame to onFrame; reconnect after a drop.
export function stream(onFrame, onStatus) {
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/api/stream`;
  const socket = new WebSocket(url);
  socket.onopen = () => onStatus(true);
  socket.onmessage = (event) => onFrame(JSON.parse(event.data));
  socket.onclose = () => { onStatus(false); setTimeout(() => stream(onFrame, onStatus), 1000); };
}

// POST raw bytes (a recording) and return the JSON reply; an error reply throws its message.
export async function upload(path, body, type) {
  const response = await fetch(path, { method: "POST", headers: { "Content-Type": type }, body });
  const data = await response.json().catch(() => ({ error: response.statusText }));
  if (!response.ok) throw new Error(data.error || `HTTP ${response.status}`);
  return data;
}
