/*
 * The child's page: the current line's big picture and words, a reward on success, the
 * picture highlighted when the prompt ladder asks for it. It has no controls: it only follows
 * the server, reconnects by itself and resyncs from the "state" sent on each connection.
 * With ?robot=1 it also shows the simulated robot (a clinic with only a screen).
 * ES5 only: Pepper's tablet runs an old Android WebView.
 */
(function (global) {
    "use strict";

    var doc = global.document;
    var body = doc.body;
    var layers = [doc.getElementById("picture-a"), doc.getElementById("picture-b")];
    var front = 0;
    var shownPicture = "";
    var praiseTimer = null;
    var figure = null;
    var PHASE_CLASSES = ["idle", "playing", "paused", "ended", "praising"];

    function query(name) {
        var match = new RegExp("[?&]" + name + "=([^&]*)").exec(global.location.search);
        return match ? decodeURIComponent(match[1]) : null;
    }

    function setClass(el, name, on) {
        var classes = (" " + el.className + " ").replace(" " + name + " ", " ");
        el.className = (on ? classes + name : classes).replace(/^\s+|\s+$/g, "");
    }

    function setText(el, text) {
        if (el.textContent !== undefined) {
            el.textContent = text;
        } else {
            el.innerText = text;
        }
    }

    /* Cross-fade to a new picture once it has loaded (or failed: never stay stuck). */
    function showPicture(url) {
        if (url === shownPicture) {
            return;
        }
        shownPicture = url;
        body.setAttribute("data-picture", url || "");
        var back = layers[1 - front];
        var swapped = false;
        function swap() {
            if (swapped || shownPicture !== url) {
                return;
            }
            swapped = true;
            setClass(back, "current", true);
            setClass(layers[front], "current", false);
            front = 1 - front;
        }
        if (!url) {
            setClass(layers[front], "current", false);
            return;
        }
        back.onload = swap;
        back.onerror = swap;
        back.src = url;
        if (back.complete) {
            swap();
        }
    }

    function setMode(mode) {
        var i;
        for (i = 0; i < PHASE_CLASSES.length; i++) {
            if (PHASE_CLASSES[i] !== "praising") {
                setClass(body, PHASE_CLASSES[i], PHASE_CLASSES[i] === mode);
            }
        }
    }

    function onState(state) {
        var phase = state.phase || "idle";
        body.setAttribute("data-phase", phase);
        if (!state.session_id || state.status === "idle" || state.status === "ready") {
            setMode("idle");
            showPicture("");
            return;
        }
        if (phase === "ended" || state.status === "ended" || state.status === "stopped") {
            setMode("ended");
            return;
        }
        setMode(phase === "paused" || state.status === "paused" ? "paused" : "playing");
        var line = state.line || null;
        if (line) {
            showPicture(line.picture_url || "");
            setText(doc.getElementById("words"), line.words || "");
        }
        setClass(doc.getElementById("picture-frame"), "highlight", !!state.highlight);
        if (phase !== "praise") {
            endPraise();
        }
    }

    function endPraise() {
        if (praiseTimer !== null) {
            global.clearTimeout(praiseTimer);
            praiseTimer = null;
        }
        setClass(body, "praising", false);
    }

    function onPraise(praise) {
        var reward = doc.getElementById("reward");
        if (praise.picture_url) {
            reward.src = praise.picture_url;
        }
        setText(doc.getElementById("praise-text"), praise.text || "");
        setClass(doc.getElementById("praise"), "strong", !!praise.strong);
        setClass(body, "praising", true);
        if (praiseTimer !== null) {
            global.clearTimeout(praiseTimer);
        }
        praiseTimer = global.setTimeout(endPraise, 3000);
    }

    function onMessage(topic, payload) {
        if (topic === "state") {
            onState(payload);
        } else if (topic === "praise") {
            onPraise(payload);
        } else if (topic === "robot") {
            if (figure) {
                figure.handle(payload);
            }
            global.ComptineVoice.handle(payload, false);
        }
    }

    /* Nothing on this page may be selected, dragged, zoomed or long-pressed. */
    function lockDown() {
        function stop(event) {
            if (event.preventDefault) {
                event.preventDefault();
            }
            return false;
        }
        doc.oncontextmenu = stop;
        doc.ondragstart = stop;
        doc.onselectstart = stop;
        doc.addEventListener("touchmove", function (event) {
            if (event.touches && event.touches.length > 1) {
                stop(event);
            }
        }, false);
        doc.addEventListener("gesturestart", stop, false);
    }

    /* The first touch unlocks speech and asks for full screen (browsers need a gesture). */
    function onFirstTouch() {
        var el = doc.documentElement;
        var full = el.requestFullscreen || el.webkitRequestFullscreen || el.webkitRequestFullScreen;
        global.ComptineVoice.unlock();
        if (full) {
            try {
                full.call(el);
            } catch (err) {
                // full screen refused: the page still fills the window
            }
        }
        doc.removeEventListener("touchstart", onFirstTouch, false);
        doc.removeEventListener("mousedown", onFirstTouch, false);
    }

    lockDown();
    doc.addEventListener("touchstart", onFirstTouch, false);
    doc.addEventListener("mousedown", onFirstTouch, false);
    if (query("robot") === "1") {
        setClass(body, "with-robot", true);
    }
    if (body.className.indexOf("with-robot") >= 0 && global.PepperFigure) {
        figure = new global.PepperFigure(doc.getElementById("robot"));
    }
    setMode("idle");
    global.comptineTablet = new global.ComptineSocket(
        body.getAttribute("data-ws"),
        onMessage,
        function () { return { speech: query("speech") !== "0" }; },
        function (connected) { setClass(body, "offline", !connected); }
    );
}(this));
