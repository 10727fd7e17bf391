/*
 * The child's page: the current line's big picture and words, a waving hand saying "your
 * turn" while the robot waits for the child, a reward on success, the picture highlighted
 * when the prompt ladder asks for it, and three stars when the rhyme is over. It has no
 * controls: it only follows the server, reconnects by itself and resyncs from the "state"
 * sent on each connection. One screen shows at a time (tablet.css fades one out, then the
 * next in). With ?robot=1 it also shows the simulated robot (a clinic with only a screen).
 * ES5 only: Pepper's tablet runs an old Android WebView.
 */
(function (global) {
    "use strict";

    var doc = global.document;
    var body = doc.body;
    var layers = [doc.getElementById("picture-a"), doc.getElementById("picture-b")];
    var front = 0;
    var shownPicture = "";
    var praising = false;
    var praiseTimer = null;
    var praiseShownAt = 0;
    var figure = null;
    var PHASE_CLASSES = ["idle", "playing", "paused", "ended", "praising"];
    // The praise stays at least this long: 0.6 s of fades (tablet.css), then 2.6 s fully
    // visible, even when the server moves on at once (the server holds it 3.5 s too).
    var PRAISE_MIN_MS = 3200;
    // The page's own words come from the catalogue (locale/, through words.js), in the
    // session's language: the page arrives with its language's (/words/<language>.js, before
    // words.js), and a session in another one fetches that language's words (loadWords). The
    // end praises only what was done (server/game/session/ending.py): "Bravo" after most lines
    // right, thanks after few, a goodbye when the therapist stopped before the end.
    var ending = "complete";
    var wanted = "";
    var shownWords = "";
    var loadingWords = false;
    var failedWords = {};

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

    function now() {
        return new Date().getTime();
    }

    /* Shrink a one-line text until it fits its box; wrap it if even the smallest does not. */
    function fitText(el, maxPx, minPx) {
        var size = maxPx;
        setClass(el, "wrapped", false);
        el.style.fontSize = size + "px";
        while (size > minPx && el.scrollWidth > el.clientWidth) {
            size -= 4;
            el.style.fontSize = size + "px";
        }
        if (el.scrollWidth > el.clientWidth) {
            setClass(el, "wrapped", true);
        }
    }

    function setFitted(id, text, maxPx, minPx) {
        var el = doc.getElementById(id);
        setText(el, text);
        fitText(el, maxPx, minPx);
    }

    /* The catalogue's words (words.js, read at each call: loadWords may bring another
       language's); the English ones should words.js be missing. */
    function _(message) {
        return typeof global._ === "function" ? global._(message) : message;
    }

    function wordsLanguage() {
        return global.Words ? global.Words.language : "en";
    }

    function endWords(end) {
        if (end === "tried") {
            return _("All done, thank you for playing!");
        }
        if (end === "stopped") {
            return _("See you soon!");
        }
        return _("All done, well done!");
    }

    function showWords() {
        var key = wordsLanguage() + " " + ending;
        if (key === shownWords) {
            return;
        }
        shownWords = key;
        setFitted("your-turn-text", _("Your turn!"), 52, 28);
        setFitted("done-text", endWords(ending), 84, 44);
    }

    /* The words of the language the page wants: its catalogue, English when it has none. */
    function catalogueFor(lang) {
        return failedWords[lang] ? "en" : lang;
    }

    function loadScript(src, done, failed) {
        var script = doc.createElement("script");
        function settle(then) {
            return function () {
                script.onload = script.onerror = null;
                body.removeChild(script);
                then();
            };
        }
        script.onload = settle(done);
        script.onerror = settle(failed);
        script.src = src;
        doc.body.appendChild(script);
    }

    /* Fetch another language's words: /words/<lang>.js sets COMPTINE_WORDS, and words.js,
       run again, makes _() read them. One language at a time; the latest wanted wins. */
    function loadWords() {
        var lang = catalogueFor(wanted);
        if (loadingWords || lang === wordsLanguage() || failedWords[lang]) {
            showWords();
            return;
        }
        loadingWords = true;
        function failed() {
            failedWords[lang] = true;
            loadingWords = false;
            loadWords();
        }
        loadScript("/words/" + encodeURIComponent(lang) + ".js", function () {
            loadScript("/static/words.js", function () {
                loadingWords = false;
                doc.documentElement.setAttribute("lang", wordsLanguage());
                loadWords();
            }, failed);
        }, failed);
    }

    function setLanguage(lang, end) {
        wanted = lang;
        ending = end;
        loadWords();
    }

    /* Show a new picture once it has loaded (or failed: never stay stuck); tablet.css fades
       the old one out before the new one in. */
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
        setLanguage(
            state.language || doc.documentElement.getAttribute("lang") || "en",
            state.ending || "complete"
        );
        setClass(body, "your-turn", phase === "respond");
        if (!state.session_id || state.status === "idle" || state.status === "ready") {
            endPraise();
            setMode("idle");
            showPicture("");
            return;
        }
        settlePraise(phase);
        if (phase === "ended" || state.status === "ended" || state.status === "stopped") {
            setMode("ended");
            return;
        }
        // The status, not the phase: once resumed, the phase says "paused" a few seconds more.
        setMode(state.status === "paused" ? "paused" : "playing");
        var line = state.line || null;
        if (line) {
            showPicture(line.picture_url || "");
            setFitted("words", line.words || "", 64, 36);
        }
        setClass(doc.getElementById("picture-frame"), "highlight", !!state.highlight);
    }

    /* The game moved on: the praise ends, once it has been seen when the game only moved to
       the pause between lines or to the end; at once for a new line, a pause or a stop. */
    function settlePraise(phase) {
        var left;
        if (!praising || phase === "praise") {
            return;
        }
        left = praiseShownAt + PRAISE_MIN_MS - now();
        if ((phase === "between" || phase === "ended") && left > 0) {
            if (praiseTimer === null) {
                praiseTimer = global.setTimeout(endPraise, left);
            }
        } else {
            endPraise();
        }
    }

    function endPraise() {
        if (praiseTimer !== null) {
            global.clearTimeout(praiseTimer);
            praiseTimer = null;
        }
        praising = false;
        setClass(body, "praising", false);
    }

    function onPraise(praise) {
        var reward = doc.getElementById("reward");
        if (praise.picture_url) {
            reward.src = praise.picture_url;
        }
        setFitted("praise-text", praise.text || "", 84, 44);
        setClass(doc.getElementById("praise"), "strong", !!praise.strong);
        // Shown until the game leaves the praise, and at least PRAISE_MIN_MS (settlePraise).
        endPraise();
        praising = true;
        praiseShownAt = now();
        setClass(body, "praising", true);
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
        function (connected) {
            setClass(body, "offline", !connected);
            if (connected) {
                failedWords = {};  // a language's words may have failed with the connection
            }
            if (!connected && global.ComptineVoice) {
                // The simulated robot's voice is this page's: nobody could cut it now.
                global.ComptineVoice.silence();
            }
        }
    );
}(this));
