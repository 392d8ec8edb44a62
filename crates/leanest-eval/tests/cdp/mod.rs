//! A minimal Chrome DevTools Protocol client over `--remote-debugging-pipe`:
//! Chromium reads NUL-terminated JSON commands on its fd 3 and writes
//! replies and events on its fd 4. A shell maps those to our pipes, so no
//! websocket client is needed.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

/// How long one command may take before the test fails.
const TIMEOUT: Duration = Duration::from_secs(60);

/// One headless Chromium, attached to its first page.
pub struct Browser {
    child: Child,
    tx: ChildStdin,
    rx: Receiver<Value>,
    next_id: u64,
    session: Option<String>,
    /// Every event received so far (console messages, exceptions...).
    pub events: Vec<Value>,
}

impl Browser {
    /// Start `browser` headless on `url` with a fresh profile in `profile`.
    pub fn launch(browser: &Path, profile: &Path, url: &str, size: (u32, u32)) -> Browser {
        let mut child = Command::new("sh")
            .arg("-c")
            // fd 3 <- our stdin, fd 4 -> our stdout; Chromium's own stdio closed.
            .arg(r#"exec "$0" "$@" 3<&0 4>&1 0</dev/null 1>/dev/null 2>/dev/null"#)
            .arg(browser)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--hide-scrollbars",
                "--remote-debugging-pipe",
            ])
            .arg(format!("--window-size={},{}", size.0, size.1))
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(url)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("chromium starts");
        let tx = child.stdin.take().unwrap();
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let (send, rx) = channel();
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            while out.read_until(0, &mut buf).map(|n| n > 0).unwrap_or(false) {
                buf.pop();
                if let Ok(v) = serde_json::from_slice::<Value>(&buf) {
                    if send.send(v).is_err() {
                        break;
                    }
                }
                buf.clear();
            }
        });
        let mut b = Browser {
            child,
            tx,
            rx,
            next_id: 0,
            session: None,
            events: Vec::new(),
        };
        // Attach to the page the command line opened.
        let page = (0..100)
            .find_map(|_| {
                let targets = b.call("Target.getTargets", json!({}));
                let found = targets["targetInfos"]
                    .as_array()
                    .and_then(|a| a.iter().find(|t| t["type"] == "page").cloned());
                if found.is_none() {
                    std::thread::sleep(Duration::from_millis(100));
                }
                found
            })
            .expect("a page target");
        let attached = b.call(
            "Target.attachToTarget",
            json!({"targetId": page["targetId"], "flatten": true}),
        );
        b.session = Some(attached["sessionId"].as_str().unwrap().to_string());
        for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
            b.call(domain, json!({}));
        }
        b
    }

    /// Send `method` with `params` (to the page once attached) and wait for
    /// its reply; panics on a protocol error.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut msg = json!({"id": id, "method": method, "params": params});
        if let Some(s) = &self.session {
            msg["sessionId"] = json!(s);
        }
        let mut bytes = serde_json::to_vec(&msg).unwrap();
        bytes.push(0);
        self.tx.write_all(&bytes).expect("write to chromium");
        self.tx.flush().unwrap();
        loop {
            let v = self
                .rx
                .recv_timeout(TIMEOUT)
                .unwrap_or_else(|_| panic!("no reply to {method} within {TIMEOUT:?}"));
            if v["id"] == json!(id) {
                assert!(v.get("error").is_none(), "{method}: {}", v["error"]);
                return v["result"].clone();
            }
            self.events.push(v);
        }
    }

    /// Evaluate `expr` in the page and return its value (JSON).
    pub fn eval(&mut self, expr: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "returnByValue": true, "awaitPromise": true}),
        );
        assert!(
            r.get("exceptionDetails").is_none(),
            "{expr}: {}",
            r["exceptionDetails"]
        );
        r["result"]["value"].clone()
    }

    /// A mouse event of `kind` (mousePressed, mouseMoved, mouseReleased) at
    /// `(x, y)` CSS pixels of the viewport, the left button held for `down`.
    pub fn mouse(&mut self, kind: &str, x: f64, y: f64, down: bool) {
        let button = if kind == "mouseMoved" && !down {
            "none"
        } else {
            "left"
        };
        self.call(
            "Input.dispatchMouseEvent",
            json!({"type": kind, "x": x, "y": y, "button": button,
                   "buttons": if down { 1 } else { 0 }, "clickCount": 1}),
        );
    }

    /// Errors the page reported: uncaught exceptions, `console.error`, and
    /// error entries of the browser log.
    pub fn errors(&mut self) -> Vec<String> {
        // Drain what arrived since the last call.
        while let Ok(v) = self.rx.try_recv() {
            self.events.push(v);
        }
        self.events
            .iter()
            .filter(|e| {
                e["method"] == "Runtime.exceptionThrown"
                    || (e["method"] == "Runtime.consoleAPICalled" && e["params"]["type"] == "error")
                    || (e["method"] == "Log.entryAdded" && e["params"]["entry"]["level"] == "error")
            })
            .map(|e| e.to_string())
            .collect()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        // Closing from the protocol lets Chromium end its helper processes.
        let _ = self
            .tx
            .write_all(b"{\"id\":0,\"method\":\"Browser.close\",\"params\":{}}\0");
        let _ = self.tx.flush();
        for _ in 0..50 {
            if matches!(self.child.try_wait(), Ok(Some(_))) {
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
