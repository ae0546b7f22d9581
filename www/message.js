// The message over the view. Each message has a source ("surface", "import", "input", "export",
// "info" or "error"), so that a success clears the complaints about the same thing and no others.
import { $ } from "./ui.js";

/** Shows and hides messages; `message` ({ text, source }) holds the one shown. */
export function createMessages(message) {
  return {
    show(text, source = "error") {
      message.source = source;
      message.text = text;
      $("message-text").textContent = text;
      $("message").hidden = false;
    },
    /** Hides the message, or with `source` only a message from it. */
    clear(source) {
      if (source && message.source !== source) return;
      message.source = null;
      message.text = null;
      $("message").hidden = true;
    },
  };
}
