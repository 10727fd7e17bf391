/*
 * A Pepper-like figure drawn on a canvas from NAOqi joint angles (the simulated robot).
 *
 * ES5 only: the tablet page loads this file too, and Pepper's tablet runs an old WebView.
 * Arms use Pepper's joint conventions (radians): ShoulderPitch 0 = arm forward, positive
 * lowers it; LShoulderRoll positive / RShoulderRoll negative = arm out to the side;
 * ElbowYaw turns the forearm about the upper arm; LElbowRoll negative / RElbowRoll
 * positive bends the elbow. Forward kinematics in the robot frame (x forward, y left, z up)
 * are projected onto the front view: the robot faces the viewer, so its left is on the right.
 */
(function (global) {
    "use strict";

    // The catalogue's words (web/static/words.js) when the page has them; the figure also
    // draws on a page without them, in English then.
    var _ = global._ || function (text, values) {
        return text.replace(/\{(\w+)\}/g, function (whole, name) {
            return values && Object.prototype.hasOwnProperty.call(values, name) ? String(values[name]) : whole;
        });
    };
    var number = global.Words ? global.Words.number : function (value) { return String(value); };

    var REST = {
        HeadYaw: 0, HeadPitch: -0.1,
        LShoulderPitch: 1.55, LShoulderRoll: 0.14, LElbowYaw: -1.2, LElbowRoll: -0.5,
        LWristYaw: 0, LHand: 0.3,
        RShoulderPitch: 1.55, RShoulderRoll: -0.14, RElbowYaw: 1.2, RElbowRoll: 0.5,
        RWristYaw: 0, RHand: 0.3,
        HipPitch: 0, HipRoll: 0, KneePitch: 0
    };
    var UPPER_ARM = 0.18;
    var FOREARM = 0.22;
    var SHOULDER_Y = 0.15;
    var SHOULDER_Z = 0.0;
    var TURN = 0.3;

    function copy(obj) {
        var out = {};
        var k;
        for (k in obj) {
            if (Object.prototype.hasOwnProperty.call(obj, k)) {
                out[k] = obj[k];
            }
        }
        return out;
    }

    function rotX(v, a) {
        var c = Math.cos(a), s = Math.sin(a);
        return [v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]];
    }

    function rotY(v, a) {
        var c = Math.cos(a), s = Math.sin(a);
        return [c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]];
    }

    function rotZ(v, a) {
        var c = Math.cos(a), s = Math.sin(a);
        return [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
    }

    /* Shoulder, elbow and wrist of one arm in the robot frame (metres). */
    function armPoints(angles, side) {
        var p = angles[side + "ShoulderPitch"];
        var r = angles[side + "ShoulderRoll"];
        var ey = angles[side + "ElbowYaw"];
        var er = angles[side + "ElbowRoll"];
        var shoulder = [0, side === "L" ? SHOULDER_Y : -SHOULDER_Y, SHOULDER_Z];
        var upper = rotY(rotZ([UPPER_ARM, 0, 0], r), p);
        var fore = rotY(rotZ(rotX(rotZ([FOREARM, 0, 0], er), ey), r), p);
        var elbow = [shoulder[0] + upper[0], shoulder[1] + upper[1], shoulder[2] + upper[2]];
        var wrist = [elbow[0] + fore[0], elbow[1] + fore[1], elbow[2] + fore[2]];
        return [shoulder, elbow, wrist];
    }

    /* A gesture's keyframes as [{t, angles: {name: value}}], whatever shape they came in. */
    function normaliseKeyframes(gesture) {
        var names = gesture.names || [];
        var frames = gesture.keyframes || [];
        var out = [];
        var i, j, src, angles;
        for (i = 0; i < frames.length; i++) {
            src = frames[i].angles || {};
            if (Object.prototype.toString.call(src) === "[object Array]") {
                angles = {};
                for (j = 0; j < names.length && j < src.length; j++) {
                    angles[names[j]] = src[j];
                }
            } else {
                angles = src;
            }
            out.push({ t: Number(frames[i].t) || 0, angles: angles });
        }
        out.sort(function (a, b) { return a.t - b.t; });
        return out;
    }

    function smooth(x) {
        return x * x * (3 - 2 * x);
    }

    function requestFrame(cb) {
        if (global.requestAnimationFrame) {
            return global.requestAnimationFrame(cb);
        }
        return global.setTimeout(function () { cb(new Date().getTime()); }, 33);
    }

    function now() {
        return new Date().getTime() / 1000;
    }

    /**
     * The figure on one canvas.
     * @param {HTMLCanvasElement} canvas
     */
    function PepperFigure(canvas) {
        this.canvas = canvas;
        this.ctx = canvas.getContext("2d");
        this.angles = copy(REST);
        this.track = null;
        this.head = null;
        this.headOwned = false;
        this.bubble = "";
        this.bubbleUntil = 0;
        this.stopped = false;
        this.running = false;
        this.heading = 0; // radians the base has turned (positive: to the robot's left)
        this.draw();
    }

    /** Play a gesture ({names, keyframes: [{t, angles}]}) at a speed (1 = as written). */
    PepperFigure.prototype.play = function (gesture, speed) {
        var frames = normaliseKeyframes(gesture || {});
        var k = speed && speed > 0 ? speed : 1;
        var start = copy(this.angles);
        var steps = [{ t: 0, angles: start }];
        var i, name, angles;
        // Every step carries every joint (the last value set), so each segment is one lerp.
        for (i = 0; i < frames.length; i++) {
            angles = copy(steps[steps.length - 1].angles);
            for (name in frames[i].angles) {
                if (Object.prototype.hasOwnProperty.call(frames[i].angles, name)) {
                    angles[name] = Number(frames[i].angles[name]) || 0;
                }
            }
            steps.push({ t: frames[i].t / k, angles: angles });
        }
        this.stopped = false;
        this.track = { start: now(), steps: steps };
        this.loop();
    };

    /** Go back to the rest posture in a second. */
    PepperFigure.prototype.rest = function () {
        this.head = null;
        this.headOwned = false;
        this.play({ keyframes: [{ t: 1.0, angles: REST }] }, 1);
    };

    /**
     * Turn the head to (yaw, pitch) over duration seconds, from where it is now. Its own
     * track, so a gesture of the arms goes on meanwhile; a new target replaces the last.
     */
    PepperFigure.prototype.look = function (yaw, pitch, duration) {
        this.stopped = false;
        this.headOwned = true;
        this.head = {
            start: now(),
            duration: duration > 0 ? duration : 0,
            from: { HeadYaw: this.angles.HeadYaw || 0, HeadPitch: this.angles.HeadPitch || 0 },
            to: { HeadYaw: Number(yaw) || 0, HeadPitch: Number(pitch) || 0 }
        };
        this.loop();
    };

    /** Freeze where it is (emergency stop). */
    PepperFigure.prototype.stop = function () {
        this.track = null;
        this.head = null;
        this.stopped = true;
        this.bubble = "";
        this.draw();
    };

    /** Show a speech bubble for about as long as the words take to say. */
    PepperFigure.prototype.say = function (text) {
        this.bubble = text || "";
        this.bubbleUntil = now() + 1.5 + 0.07 * this.bubble.length;
        this.loop();
    };

    PepperFigure.prototype.loop = function () {
        var self = this;
        if (this.running) {
            return;
        }
        this.running = true;
        requestFrame(function tick() {
            var busy = self.advance();
            self.draw();
            if (busy) {
                requestFrame(tick);
            } else {
                self.running = false;
            }
        });
    };

    /* Move the head along its own track; true while it still turns. */
    PepperFigure.prototype.advanceHead = function () {
        var head = this.head;
        if (!head) {
            return false;
        }
        var x = head.duration > 0 ? (now() - head.start) / head.duration : 1;
        var done = x >= 1;
        x = done ? 1 : smooth(x);
        this.angles.HeadYaw = head.from.HeadYaw + (head.to.HeadYaw - head.from.HeadYaw) * x;
        this.angles.HeadPitch = head.from.HeadPitch + (head.to.HeadPitch - head.from.HeadPitch) * x;
        if (done) {
            this.head = null;
        }
        return !done;
    };

    /* Move the angles along the current track; true while something still changes. */
    PepperFigure.prototype.advance = function () {
        var busy = this.bubble !== "" && now() < this.bubbleUntil;
        if (!busy) {
            this.bubble = "";
        }
        if (this.advanceHead()) {
            busy = true;
        }
        if (!this.track) {
            return busy;
        }
        var t = now() - this.track.start;
        var steps = this.track.steps;
        var i, a, b, x;
        for (i = 1; i < steps.length; i++) {
            if (t <= steps[i].t) {
                break;
            }
        }
        if (i >= steps.length) {
            this.setAngles(steps[steps.length - 1].angles, 1, steps[steps.length - 1].angles);
            this.track = null;
            return busy;
        }
        a = steps[i - 1];
        b = steps[i];
        x = b.t > a.t ? smooth((t - a.t) / (b.t - a.t)) : 1;
        this.setAngles(a.angles, x, b.angles);
        return true;
    };

    /*
     * Joints at fraction x between two steps. Once the head has been told where to look,
     * it is the head's own track that moves it (a gesture's steps carry only the head angle
     * it started from); rest() hands it back.
     */
    PepperFigure.prototype.setAngles = function (from, x, to) {
        var name;
        for (name in to) {
            if (this.headOwned && (name === "HeadYaw" || name === "HeadPitch")) {
                continue;
            }
            if (Object.prototype.hasOwnProperty.call(to, name)) {
                this.angles[name] = from[name] + (to[name] - from[name]) * x;
            }
        }
    };

    PepperFigure.prototype.draw = function () {
        var ctx = this.ctx;
        var w = this.canvas.width, h = this.canvas.height;
        var s = Math.min(w / 0.9, h / 1.25);
        var cx = w / 2;
        var cy = h * 0.34;
        var self = this;
        // A slight turn about the vertical axis, so arms pointing at the viewer still show.
        // A base turn adds to it (the robot faces the viewer: its left is the screen's right).
        var turnC = Math.cos(TURN + this.heading), turnS = Math.sin(TURN + this.heading);
        function px(p) {
            return [cx + (p[1] * turnC + p[0] * turnS) * s, cy - p[2] * s];
        }
        ctx.clearRect(0, 0, w, h);
        ctx.lineCap = "round";
        ctx.lineJoin = "round";

        var left = armPoints(this.angles, "L");
        var right = armPoints(this.angles, "R");
        // Arms reaching behind the body are drawn first, so the torso hides them.
        var behind = [], front = [];
        (left[2][0] < -0.02 ? behind : front).push(left);
        (right[2][0] < -0.02 ? behind : front).push(right);
        var i;
        for (i = 0; i < behind.length; i++) {
            this.drawArm(behind[i], px, s);
        }

        // Base and legs: a white cone on wheels.
        ctx.fillStyle = "#f4f6f8";
        ctx.strokeStyle = "#9aa5b1";
        ctx.lineWidth = Math.max(1, s * 0.006);
        ctx.beginPath();
        ctx.moveTo(cx - 0.09 * s, cy + 0.22 * s);
        ctx.lineTo(cx + 0.09 * s, cy + 0.22 * s);
        ctx.lineTo(cx + 0.2 * s, cy + 0.8 * s);
        ctx.lineTo(cx - 0.2 * s, cy + 0.8 * s);
        ctx.closePath();
        ctx.fill();
        ctx.stroke();

        // Torso.
        ctx.beginPath();
        ctx.moveTo(cx - 0.17 * s, cy - 0.02 * s);
        ctx.lineTo(cx + 0.17 * s, cy - 0.02 * s);
        ctx.lineTo(cx + 0.12 * s, cy + 0.26 * s);
        ctx.lineTo(cx - 0.12 * s, cy + 0.26 * s);
        ctx.closePath();
        ctx.fill();
        ctx.stroke();

        // The tablet on its chest.
        ctx.fillStyle = "#1f2933";
        ctx.fillRect(cx - 0.085 * s, cy + 0.04 * s, 0.17 * s, 0.11 * s);
        ctx.fillStyle = "#7cc4fa";
        ctx.fillRect(cx - 0.075 * s, cy + 0.05 * s, 0.15 * s, 0.09 * s);

        // Head: yaw slides the face sideways, pitch up or down.
        var yaw = this.angles.HeadYaw || 0;
        var pitch = this.angles.HeadPitch || 0;
        var hx = cx, hy = cy - 0.14 * s, hr = 0.1 * s;
        ctx.fillStyle = "#f4f6f8";
        ctx.beginPath();
        ctx.arc(hx, hy, hr, 0, Math.PI * 2);
        ctx.fill();
        ctx.stroke();
        var fx = hx - Math.sin(yaw) * hr * 0.6 + Math.sin(this.heading) * hr * 0.6;
        var fy = hy + Math.sin(pitch) * hr * 0.6;
        ctx.fillStyle = "#2186eb";
        ctx.beginPath();
        ctx.arc(fx - 0.035 * s, fy - 0.01 * s, 0.018 * s, 0, Math.PI * 2);
        ctx.arc(fx + 0.035 * s, fy - 0.01 * s, 0.018 * s, 0, Math.PI * 2);
        ctx.fill();
        ctx.strokeStyle = "#9aa5b1";
        ctx.beginPath();
        ctx.arc(fx, fy + 0.03 * s, 0.02 * s, 0.15 * Math.PI, 0.85 * Math.PI);
        ctx.stroke();

        for (i = 0; i < front.length; i++) {
            this.drawArm(front[i], px, s);
        }
        if (this.bubble) {
            self.drawBubble(this.bubble, w);
        }
        if (Math.abs(this.heading) > 0.01) {
            ctx.fillStyle = "#52606d";
            ctx.font = Math.round(s * 0.04) + "px sans-serif";
            ctx.textAlign = "left";
            var degrees = number(Math.round(Math.abs(this.heading) * 180 / Math.PI));
            ctx.fillText(this.heading > 0
                ? _("base turned {degrees}\u00b0 to its left", { degrees: degrees })
                : _("base turned {degrees}\u00b0 to its right", { degrees: degrees }), 6, h - 6);
        }
        if (this.stopped) {
            ctx.fillStyle = "rgba(200, 30, 30, 0.85)";
            ctx.font = "bold " + Math.round(s * 0.05) + "px sans-serif";
            ctx.textAlign = "center";
            ctx.fillText(_("STOP"), cx, h - 0.04 * s);
        }
    };

    PepperFigure.prototype.drawArm = function (pts, px, s) {
        var ctx = this.ctx;
        var a = px(pts[0]), b = px(pts[1]), c = px(pts[2]);
        ctx.strokeStyle = "#9aa5b1";
        ctx.lineWidth = 0.065 * s;
        ctx.beginPath();
        ctx.moveTo(a[0], a[1]);
        ctx.lineTo(b[0], b[1]);
        ctx.lineTo(c[0], c[1]);
        ctx.stroke();
        ctx.strokeStyle = "#f4f6f8";
        ctx.lineWidth = 0.05 * s;
        ctx.stroke();
        ctx.fillStyle = "#e4e7eb";
        ctx.beginPath();
        ctx.arc(c[0], c[1], 0.03 * s, 0, Math.PI * 2);
        ctx.fill();
    };

    /**
     * Split ``text`` into lines no wider than ``maxWidth`` with the context's font; a word
     * wider than a line is cut. Returns at most ``maxLines`` lines, the last one ending in
     * "..." when the text goes on.
     */
    function wrapLines(ctx, text, maxWidth, maxLines) {
        var words = text.replace(/^\s+|\s+$/g, "").split(/\s+/);
        var lines = [];
        var line = "";
        var i, word, tried;
        for (i = 0; i < words.length; i++) {
            word = words[i];
            while (ctx.measureText(word).width > maxWidth && word.length > 1) {
                var cut = word.length - 1;
                while (cut > 1 && ctx.measureText(word.slice(0, cut)).width > maxWidth) {
                    cut--;
                }
                if (line) {
                    lines.push(line);
                    line = "";
                }
                lines.push(word.slice(0, cut));
                word = word.slice(cut);
            }
            tried = line ? line + " " + word : word;
            if (line && ctx.measureText(tried).width > maxWidth) {
                lines.push(line);
                line = word;
            } else {
                line = tried;
            }
        }
        if (line) {
            lines.push(line);
        }
        if (lines.length > maxLines) {
            lines = lines.slice(0, maxLines);
            var last = lines[maxLines - 1];
            while (last && ctx.measureText(last + "...").width > maxWidth) {
                last = last.slice(0, -1);
            }
            lines[maxLines - 1] = last + "...";
        }
        return lines;
    }

    /** The speech bubble: the words wrapped inside the canvas (smaller type when long). */
    PepperFigure.prototype.drawBubble = function (text, w) {
        var ctx = this.ctx;
        var pad = 6;
        var inner = w - 2 * pad - 12;
        var size = Math.max(12, Math.round(w / 22));
        ctx.font = size + "px sans-serif";
        var lines = wrapLines(ctx, text, inner, 4);
        if (lines.length > 2) { // a long sentence: smaller type, so it covers less of the robot
            size = Math.max(11, Math.round(size * 0.85));
            ctx.font = size + "px sans-serif";
            lines = wrapLines(ctx, text, inner, 4);
        }
        var widest = 0;
        var i;
        for (i = 0; i < lines.length; i++) {
            widest = Math.max(widest, ctx.measureText(lines[i]).width);
        }
        var lineH = Math.round(size * 1.25);
        var bw = Math.min(w - 2 * pad, widest + 12);
        var bh = lines.length * lineH + 8;
        var x = (w - bw) / 2;
        var y = 4;
        ctx.fillStyle = "rgba(255, 255, 255, 0.95)";
        ctx.strokeStyle = "#52606d";
        ctx.lineWidth = 1;
        ctx.fillRect(x, y, bw, bh);
        ctx.strokeRect(x, y, bw, bh);
        ctx.fillStyle = "#1f2933";
        ctx.textAlign = "center";
        ctx.textBaseline = "top";
        for (i = 0; i < lines.length; i++) {
            ctx.fillText(lines[i], w / 2, y + 4 + i * lineH + Math.round((lineH - size) / 2));
        }
        ctx.textBaseline = "alphabetic";
    };

    PepperFigure.wrapLines = wrapLines;

    /** Apply one "robot" event of the simulated robot to the figure. */
    PepperFigure.prototype.handle = function (event) {
        if (!event) {
            return;
        }
        if (event.action === "gesture" && event.gesture) {
            this.play(event.gesture, event.speed);
        } else if (event.action === "speak") {
            this.say(event.text);
        } else if (event.action === "look") {
            this.look(event.yaw, event.pitch, event.duration_s);
        } else if (event.action === "rest") {
            this.rest();
        } else if (event.action === "stop") {
            this.stop();
        } else if (event.action === "turn_base") {
            this.heading = Number(event.heading_rad) || 0;
            this.draw();
        }
    };

    PepperFigure.REST = REST;
    PepperFigure.armPoints = armPoints;
    global.PepperFigure = PepperFigure;
}(this));
