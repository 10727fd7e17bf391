/*
 * A WebSocket that reconnects by itself, with backoff, and greets the server on every
 * (re)connection so the server resyncs the page with the current state.
 * ES5 only (the tablet page loads it).
 */
(function (global) {
    var LOGIN_ENDED = 4401; // server/auth/socket_logins.py
    "use strict";

    /**
     * @param {string} path e.g. "/ws/tablet"
     * @param {function(string, Object)} onMessage called with (topic, payload)
     * @param {function(): Object} hello the payload of the "hello" sent on each connection
     * @param {function(boolean, string)} onStatus called with true when connected, false when
     *     not (and "login_ended" when the server closed it because the login ended)
     */
    function ComptineSocket(path, onMessage, hello, onStatus) {
        this.path = path;
        this.onMessage = onMessage;
        this.hello = hello;
        this.onStatus = onStatus || function () {};
        this.attempts = 0;
        this.ws = null;
        this.timer = null;
        this.connect();
    }

    ComptineSocket.prototype.url = function () {
        var loc = global.location;
        var scheme = loc.protocol === "https:" ? "wss://" : "ws://";
        return scheme + loc.host + this.path;
    };

    ComptineSocket.prototype.connect = function () {
        var self = this;
        var ws;
        this.timer = null;
        try {
            ws = new global.WebSocket(this.url());
        } catch (err) {
            this.retry();
            return;
        }
        this.ws = ws;
        ws.onopen = function () {
            self.attempts = 0;
            self.onStatus(true);
            self.send("hello", self.hello());
        };
        ws.onmessage = function (event) {
            var msg;
            try {
                msg = JSON.parse(event.data);
            } catch (err) {
                return;
            }
            if (msg && typeof msg.topic === "string") {
                self.onMessage(msg.topic, msg.payload || {});
            }
        };
        ws.onclose = function (event) {
            if (self.ws === ws) {
                self.ws = null;
                // The server ended this page's login (4401): no point in knocking again.
                var ended = event && event.code === LOGIN_ENDED;
                self.onStatus(false, ended ? "login_ended" : "");
                if (!ended) {
                    self.retry();
                }
            }
        };
        ws.onerror = function () {
            try {
                ws.close();
            } catch (err) {
                // already closing
            }
        };
    };

    /* Wait 0.5 s, 1 s, 2 s ... up to 10 s (plus a little jitter), then connect again. */
    ComptineSocket.prototype.retry = function () {
        var self = this;
        if (this.timer !== null) {
            return;
        }
        var delay = Math.min(10000, 500 * Math.pow(2, this.attempts)) + Math.random() * 250;
        this.attempts += 1;
        this.timer = global.setTimeout(function () { self.connect(); }, delay);
    };

    /** Send one message; false when not connected (it is not queued). */
    ComptineSocket.prototype.send = function (topic, payload) {
        if (!this.ws || this.ws.readyState !== 1) {
            return false;
        }
        this.ws.send(JSON.stringify({ topic: topic, payload: payload || {} }));
        return true;
    };

    global.ComptineSocket = ComptineSocket;
}(this));
