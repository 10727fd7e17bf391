/*
 * The simulated robot's voice: the browser's speech synthesis, and line audio files.
 * Only the page the server names as speaker (payload.speak) says anything, so a tablet
 * and a dashboard open side by side never talk over each other. ES5 only.
 */
(function (global) {
    "use strict";

    var LANGS = { fr: "fr-FR", en: "en-GB" };
    var audio = null;
    var audioStop = null;

    function synth() {
        return global.speechSynthesis || null;
    }

    function stopAudio() {
        if (audioStop !== null) {
            global.clearTimeout(audioStop);
            audioStop = null;
        }
        if (audio) {
            try {
                audio.pause();
            } catch (err) {
                // nothing playing
            }
            audio = null;
        }
    }

    function playAudio(url, start, end) {
        stopAudio();
        if (!url || !global.Audio) {
            return;
        }
        var a = new global.Audio(url);
        audio = a;
        a.onloadedmetadata = function () {
            if (start) {
                a.currentTime = start;
            }
        };
        var started = a.play();
        if (started && typeof started["catch"] === "function") {
            started["catch"](function () {});
        }
        if (end && end > (start || 0)) {
            audioStop = global.setTimeout(stopAudio, (end - (start || 0)) * 1000);
        }
    }

    function speak(text, language) {
        var s = synth();
        if (!s || !text || !global.SpeechSynthesisUtterance) {
            return;
        }
        var u = new global.SpeechSynthesisUtterance(text);
        u.lang = LANGS[language] || language || "fr-FR";
        u.rate = 0.9;
        s.speak(u);
    }

    /** Cut the speech and the sound now (a stop, or the server gone). */
    function silence() {
        var s = synth();
        stopAudio();
        if (s) {
            s.cancel();
        }
    }

    /** Speak or play one "robot" event if this page is the speaker. */
    function handle(event, muted) {
        if (!event) {
            return;
        }
        if (event.action === "stop" || event.action === "stop_audio") {
            silence(); // stop_audio cuts speech too, as the robot's own does
            return;
        }
        if (!event.speak || muted) {
            return;
        }
        if (event.action === "speak") {
            speak(event.text, event.language);
        } else if (event.action === "audio") {
            playAudio(event.url, event.start_s, event.end_s);
        }
    }

    /* Browsers let a page speak only after a touch or click: say nothing once, on the first. */
    function unlock() {
        var s = synth();
        if (s && global.SpeechSynthesisUtterance) {
            var u = new global.SpeechSynthesisUtterance(" ");
            u.volume = 0;
            s.speak(u);
        }
    }

    global.ComptineVoice = { handle: handle, unlock: unlock, stopAudio: stopAudio, silence: silence };
}(this));
