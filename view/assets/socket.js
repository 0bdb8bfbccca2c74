// The page's WebSocket to the view: connects, reconnects a second after it closes, and hands each message to
// the handler of its type (hello, frame, reply). view.socket is the open socket, or null.
export function connectSocket(view, handlers) {
  const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws");
  view.socket = ws;
  ws.onopen = () => handlers.open();
  ws.onmessage = (event) => {
    let message;
    try {
      message = JSON.parse(event.data);
    } catch (e) {
      return;
    }
    if (message.type === "hello") handlers.hello(message);
    else if (message.type === "frame") handlers.frame(message);
    else if (message.type === "reply") handlers.reply(message);
  };
  ws.onclose = () => {
    view.socket = null;
    handlers.close();
    setTimeout(() => connectSocket(view, handlers), 1000);
  };
}

// Sends request as JSON; false, and nothing sent, when the socket is not open.
export function sendRequest(view, request) {
  if (!view.socket || view.socket.readyState !== WebSocket.OPEN) return false;
  view.socket.send(JSON.stringify(request));
  return true;
}
