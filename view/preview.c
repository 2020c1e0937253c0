/*
 * olhar preview: one self-contained HTML page with a 2D face that plays
 * an animation's FAP frames. The page is XHTML-compatible markup (its
 * style and scripts sit in CDATA sections), so it parses as XML as well
 * as HTML; it loads nothing from the network (its Content-Security-Policy
 * forbids it) and uses the system's fonts. Only the FAPs that move are
 * stored: each as base64 of little-endian Int16 values, divided by a
 * whole-number scale when the channel's range needs more than 16 bits.
 * The page's script API is documented in docs/view.md. The face, its
 * style, the player and the data are also given on their own
 * (view_player_*), for other pages that play animations: a study's
 * session pages.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "view/view.h"

/* The page up to its title. */
static const char *const page_head[] = {
	"<!DOCTYPE html>\n",
	"<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n",
	"<head>\n",
	"<meta charset=\"utf-8\"/>\n",
	"<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'\"/>\n",
	"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n",
	"<meta name=\"generator\" content=\"olhar preview\"/>\n",
	NULL,
};

/* The preview page's own style, up to its heading (the player's rules,
 * player_style, come inside the same sheet). */
static const char *const page_style_open[] = {
	"<style>/*<![CDATA[*/\n",
	"body { margin: 0; background: #eef1f5; color: #222;\n",
	"  font-family: system-ui, -apple-system, \"Segoe UI\", sans-serif; }\n",
	"main { max-width: 460px; margin: 0 auto; padding: 12px; }\n",
	"h1 { font-size: 17px; margin: 4px 0 8px; overflow-wrap: anywhere; }\n",
	NULL,
};

static const char *const page_style_close[] = {
	"/*]]>*/</style>\n",
	"</head>\n",
	"<body>\n",
	"<main>\n",
	NULL,
};

/* The player's style rules: the face and its controls. */
static const char *const player_style[] = {
	"#face { display: block; width: 100%; height: auto; background: #f8fafc;\n",
	"  border: 1px solid #cdd5df; border-radius: 6px; }\n",
	".controls { display: flex; align-items: center; gap: 10px; margin-top: 10px; }\n",
	"#play { min-width: 72px; padding: 5px 10px; font: inherit; }\n",
	"#slider { flex: 1; }\n",
	"dl.readouts { display: grid; grid-template-columns: max-content 1fr; gap: 2px 10px;\n",
	"  margin: 10px 0; font-variant-numeric: tabular-nums; }\n",
	"dl.readouts dt { color: #555; }\n",
	"dl.readouts dd { margin: 0; overflow-wrap: anywhere; }\n",
	".keys { color: #555; font-size: 13px; }\n",
	NULL,
};

/* The face (inline SVG; ids are what the player drives) and the controls. */
static const char *const player_face[] = {
	"<defs>\n",
	"<clipPath id=\"clip-eye-left\"><ellipse cx=\"48\" cy=\"-20\" rx=\"30\" ry=\"16\"/></clipPath>\n",
	"<clipPath id=\"clip-eye-right\"><ellipse cx=\"-48\" cy=\"-20\" rx=\"30\" ry=\"16\"/></clipPath>\n",
	"</defs>\n",
	"<path d=\"M -175 235 Q -165 168 -60 156 L 60 156 Q 165 168 175 235 Z\" fill=\"#55779a\"/>\n",
	"<rect x=\"-34\" y=\"110\" width=\"68\" height=\"56\" fill=\"#e3b286\"/>\n",
	"<g id=\"head\">\n",
	"<ellipse cx=\"-121\" cy=\"-5\" rx=\"15\" ry=\"30\" fill=\"#eebf94\" stroke=\"#a0704c\" stroke-width=\"2\"/>\n",
	"<ellipse cx=\"121\" cy=\"-5\" rx=\"15\" ry=\"30\" fill=\"#eebf94\" stroke=\"#a0704c\" stroke-width=\"2\"/>\n",
	"<ellipse cx=\"0\" cy=\"0\" rx=\"120\" ry=\"152\" fill=\"#f2c9a0\" stroke=\"#a0704c\" stroke-width=\"2\"/>\n",
	"<path d=\"M -118 -40 Q -125 -150 0 -156 Q 125 -150 118 -40 Q 100 -110 0 -112 Q -100 -110 -118 -40 Z\" fill=\"#4a3426\"/>\n",
	"<g id=\"features\">\n",
	"<g id=\"eye-right\">\n",
	"<ellipse id=\"sclera-right\" cx=\"-48\" cy=\"-20\" rx=\"30\" ry=\"16\" fill=\"#ffffff\"/>\n",
	"<g clip-path=\"url(#clip-eye-right)\">\n",
	"<circle id=\"iris-right\" cx=\"-48\" cy=\"-20\" r=\"11\" fill=\"#4f7a5a\"/>\n",
	"<circle id=\"pupil-right\" cx=\"-48\" cy=\"-20\" r=\"4.5\" fill=\"#111111\"/>\n",
	"<rect id=\"upper-lid-right\" x=\"-80\" y=\"-60\" width=\"64\" height=\"29\" fill=\"#ecbd93\"/>\n",
	"<rect id=\"lower-lid-right\" x=\"-80\" y=\"-9\" width=\"64\" height=\"29\" fill=\"#ecbd93\"/>\n",
	"<line id=\"lash-right\" x1=\"-80\" y1=\"-31\" x2=\"-16\" y2=\"-31\" stroke=\"#3b2a20\" stroke-width=\"2\"/>\n",
	"</g>\n",
	"<ellipse cx=\"-48\" cy=\"-20\" rx=\"30\" ry=\"16\" fill=\"none\" stroke=\"#a0704c\" stroke-width=\"1.5\"/>\n",
	"</g>\n",
	"<g id=\"eye-left\">\n",
	"<ellipse id=\"sclera-left\" cx=\"48\" cy=\"-20\" rx=\"30\" ry=\"16\" fill=\"#ffffff\"/>\n",
	"<g clip-path=\"url(#clip-eye-left)\">\n",
	"<circle id=\"iris-left\" cx=\"48\" cy=\"-20\" r=\"11\" fill=\"#4f7a5a\"/>\n",
	"<circle id=\"pupil-left\" cx=\"48\" cy=\"-20\" r=\"4.5\" fill=\"#111111\"/>\n",
	"<rect id=\"upper-lid-left\" x=\"16\" y=\"-60\" width=\"64\" height=\"29\" fill=\"#ecbd93\"/>\n",
	"<rect id=\"lower-lid-left\" x=\"16\" y=\"-9\" width=\"64\" height=\"29\" fill=\"#ecbd93\"/>\n",
	"<line id=\"lash-left\" x1=\"16\" y1=\"-31\" x2=\"80\" y2=\"-31\" stroke=\"#3b2a20\" stroke-width=\"2\"/>\n",
	"</g>\n",
	"<ellipse cx=\"48\" cy=\"-20\" rx=\"30\" ry=\"16\" fill=\"none\" stroke=\"#a0704c\" stroke-width=\"1.5\"/>\n",
	"</g>\n",
	"<path id=\"brow-right\" d=\"M -16 -50 Q -46 -64 -78 -50\" fill=\"none\" stroke=\"#4a3426\" stroke-width=\"6\" stroke-linecap=\"round\"/>\n",
	"<path id=\"brow-left\" d=\"M 16 -50 Q 46 -64 78 -50\" fill=\"none\" stroke=\"#4a3426\" stroke-width=\"6\" stroke-linecap=\"round\"/>\n",
	"<path d=\"M 0 -8 L -11 38 Q 0 46 11 38\" fill=\"none\" stroke=\"#a0704c\" stroke-width=\"2\" stroke-linejoin=\"round\"/>\n",
	"<g id=\"mouth\">\n",
	"<ellipse id=\"mouth-inside\" cx=\"0\" cy=\"88\" rx=\"29\" ry=\"0\" fill=\"#5a1e24\"/>\n",
	"<path id=\"upper-lip\" d=\"M -36 88 Q 0 88 36 88\" fill=\"none\" stroke=\"#b5545c\" stroke-width=\"4\" stroke-linecap=\"round\"/>\n",
	"<path id=\"lower-lip\" d=\"M -36 88 Q 0 88 36 88\" fill=\"none\" stroke=\"#b5545c\" stroke-width=\"4\" stroke-linecap=\"round\"/>\n",
	"</g>\n",
	"</g>\n",
	"</g>\n",
	"</svg>\n",
	NULL,
};

/* The words of the player in English, the preview's. */
static const struct view_player_words english_words = {
	.face = "the character's face", .play = "Play", .pause = "Pause",
	.frame = "frame", .time = "time",
	.keys = "Space plays and pauses; the arrows step one frame (with Shift, "
		"one second); Home and End go to the ends.",
};

/* The readout of the action, which a blinded page leaves out. */
static const char *const action_readout =
	"<dt>action</dt><dd id=\"action-readout\"></dd>\n";


/* The player: window.olharPlayer (see docs/view.md for its API). */
static const char *const player_script[] = {
	"(function () {\n",
	"  'use strict';\n",
	"  /* The player of olhar's pages: the preview and a study's sessions.\n",
	"     window.olharPlayer(data) drives the page's face (the ids of the face's\n",
	"     markup) with one animation's data and returns its script API; load(data)\n",
	"     swaps the animation. The data hold the FAPs that move as base64 of\n",
	"     little-endian Int16 arrays, each with the scale its values were divided\n",
	"     by, the FAPs that stay put as one value, and the actions as\n",
	"     [first frame, name, behaviour]. */\n",
	"  var FAP_COUNT = 68;\n",
	"  var AU = 1e-5;                       /* radians in one angle unit */\n",
	"  var IRIS_RADIUS = 11;\n",
	"  var IRISD = 2 * IRIS_RADIUS;         /* iris diameter, the lids' unit */\n",
	"  var EYEBALL_RADIUS = 26;             /* turns the eye's angle into px */\n",
	"  var ENS = 65;                        /* eye-nose separation, the brows' unit */\n",
	"  var MNS = 40;                        /* mouth-nose separation, jaw and corners */\n",
	"  var MW = 72;                         /* mouth width, the stretch unit */\n",
	"  var MOUTH_Y = 88;\n",
	"  var NECK_Y = 130;                    /* the head tilts about this point */\n",
	"  var LID_REACH = 40;                  /* the lid shapes' extent from the eye */\n",
	"  /* The character's left eye is on the viewer's right. FAP numbers per\n",
	"     side: odd numbers are the character's left. */\n",
	"  var SIDES = {\n",
	"    left: { x: 48, y: -20, yaw: 23, pitch: 25, upper: 19, lower: 21,\n",
	"            pupil: 29, brow: [31, 33, 35], stretch: 6, corner: 12 },\n",
	"    right: { x: -48, y: -20, yaw: 24, pitch: 26, upper: 20, lower: 22,\n",
	"             pupil: 30, brow: [32, 34, 36], stretch: 7, corner: 13 }\n",
	"  };\n",
	"  /* Brow points (inner, medial, outer) at rest, for the viewer-right brow;\n",
	"     the other brow mirrors them. */\n",
	"  var BROW = [{ x: 16, y: -50 }, { x: 46, y: -57 }, { x: 78, y: -50 }];\n",
	"\n",
	"  /* The FAPs the page is asked to ignore: \"#ignore=23,24\" in its address\n",
	"     (a diagnostic, so a test can show that a check needs that channel). */\n",
	"  function ignoredFaps() {\n",
	"    var found = /(?:^#|&)ignore=([0-9,]*)/.exec(window.location.hash);\n",
	"    var list = [];\n",
	"    if (found) {\n",
	"      found[1].split(',').forEach(function (text) {\n",
	"        var fap = parseInt(text, 10);\n",
	"        if (fap >= 1 && fap <= FAP_COUNT) list.push(fap);\n",
	"      });\n",
	"    }\n",
	"    return list;\n",
	"  }\n",
	"\n",
	"  /* Decodes one channel's base64 Int16 values into an Int32Array. */\n",
	"  function decodeChannel(text, frames, scale) {\n",
	"    var bytes = window.atob(text);\n",
	"    var values = new Int32Array(frames);\n",
	"    for (var i = 0; i < frames; i++) {\n",
	"      var low = bytes.charCodeAt(2 * i);\n",
	"      var high = bytes.charCodeAt(2 * i + 1);\n",
	"      var value = high * 256 + low;\n",
	"      if (value >= 32768) value -= 65536;\n",
	"      values[i] = value * scale;\n",
	"    }\n",
	"    return values;\n",
	"  }\n",
	"\n",
	"  function element(id) { return document.getElementById(id); }\n",
	"  function number(x) { return (Math.round(x * 100) / 100).toString(); }\n",
	"  function degrees(radians) { return radians * 180 / Math.PI; }\n",
	"\n",
	"  /* \"m:ss.mmm\" for a time in seconds. */\n",
	"  function clock(seconds) {\n",
	"    var millis = Math.round(seconds * 1000);\n",
	"    var minutes = Math.floor(millis / 60000);\n",
	"    var rest = (millis % 60000) / 1000;\n",
	"    return minutes + ':' + (rest < 10 ? '0' : '') + rest.toFixed(3);\n",
	"  }\n",
	"\n",
	"  window.olharPlayer = function (initial) {\n",
	"    var ignored = ignoredFaps();\n",
	"    var data = null;\n",
	"    var channels = [];\n",
	"    var constants = [];\n",
	"    var current = 0;\n",
	"    /* A stretch of a longer animation shows the animation's own frame\n",
	"       numbers and times: its frame 0 is the animation's frame data.first. */\n",
	"    var first = 0;\n",
	"    var duration = 0;\n",
	"\n",
	"    /* FAP fap's value in frame. */\n",
	"    function value(fap, frame) {\n",
	"      var channel = channels[fap];\n",
	"      return channel === null ? constants[fap] : channel[frame];\n",
	"    }\n",
	"\n",
	"    var parts = {\n",
	"      head: element('head'),\n",
	"      features: element('features'),\n",
	"      mouthInside: element('mouth-inside'),\n",
	"      upperLip: element('upper-lip'),\n",
	"      lowerLip: element('lower-lip'),\n",
	"      slider: element('slider'),\n",
	"      play: element('play'),\n",
	"      frame: element('frame-readout'),\n",
	"      time: element('time-readout'),\n",
	"      action: element('action-readout')\n",
	"    };\n",
	"    Object.keys(SIDES).forEach(function (side) {\n",
	"      var s = SIDES[side];\n",
	"      s.sclera = element('sclera-' + side);\n",
	"      s.iris = element('iris-' + side);\n",
	"      s.pupilShape = element('pupil-' + side);\n",
	"      s.upperLid = element('upper-lid-' + side);\n",
	"      s.lowerLid = element('lower-lid-' + side);\n",
	"      s.lash = element('lash-' + side);\n",
	"      s.browShape = element('brow-' + side);\n",
	"    });\n",
	"\n",
	"    /* Turns and tilts the head: yaw and pitch move the skull and, further,\n",
	"       the features (a turn seen from the front); roll rotates about the neck. */\n",
	"    function drawHead(frame) {\n",
	"      var pitch = value(48, frame) * AU;\n",
	"      var yaw = value(49, frame) * AU;\n",
	"      var roll = value(50, frame) * AU;\n",
	"      /* yaw > 0 is the character's left, the viewer's right; roll > 0 tilts\n",
	"         to the character's right, which is counter-clockwise on screen. */\n",
	"      parts.head.setAttribute('transform', 'rotate(' + number(-degrees(roll)) +\n",
	"        ' 0 ' + NECK_Y + ') translate(' + number(45 * Math.sin(yaw)) + ' ' +\n",
	"        number(30 * Math.sin(pitch)) + ')');\n",
	"      parts.features.setAttribute('transform', 'translate(' +\n",
	"        number(32 * Math.sin(yaw)) + ' ' + number(22 * Math.sin(pitch)) + ')');\n",
	"    }\n",
	"\n",
	"    /* Places one eye's iris and pupil and its lids. */\n",
	"    function drawEye(s, frame) {\n",
	"      var yaw = value(s.yaw, frame) * AU;\n",
	"      var pitch = value(s.pitch, frame) * AU;\n",
	"      var x = s.x + EYEBALL_RADIUS * Math.sin(yaw);\n",
	"      var y = s.y + EYEBALL_RADIUS * Math.sin(pitch);\n",
	"      var pupil = 4.5 + 0.5 * value(s.pupil, frame) / 1024 * IRISD;\n",
	"      s.iris.setAttribute('cx', number(x));\n",
	"      s.iris.setAttribute('cy', number(y));\n",
	"      s.pupilShape.setAttribute('cx', number(x));\n",
	"      s.pupilShape.setAttribute('cy', number(y));\n",
	"      s.pupilShape.setAttribute('r', number(Math.max(1, pupil)));\n",
	"      var upper = s.y - IRIS_RADIUS + value(s.upper, frame) / 1024 * IRISD;\n",
	"      var lower = s.y + IRIS_RADIUS - value(s.lower, frame) / 1024 * IRISD;\n",
	"      if (upper > lower) upper = lower;   /* the lids meet: the eye is shut */\n",
	"      s.upperLid.setAttribute('y', number(s.y - LID_REACH));\n",
	"      s.upperLid.setAttribute('height', number(upper - (s.y - LID_REACH)));\n",
	"      s.lowerLid.setAttribute('y', number(lower));\n",
	"      s.lowerLid.setAttribute('height', number(s.y + LID_REACH - lower));\n",
	"      s.lash.setAttribute('y1', number(upper));\n",
	"      s.lash.setAttribute('y2', number(upper));\n",
	"    }\n",
	"\n",
	"    /* Draws one brow through its inner, medial and outer points. */\n",
	"    function drawBrow(s, frame) {\n",
	"      var mirror = s.x > 0 ? 1 : -1;\n",
	"      var points = BROW.map(function (point, i) {\n",
	"        return { x: mirror * point.x,\n",
	"                 y: point.y - value(s.brow[i], frame) / 1024 * ENS };\n",
	"      });\n",
	"      /* The control point that makes the curve pass the medial point. */\n",
	"      var cx = 2 * points[1].x - (points[0].x + points[2].x) / 2;\n",
	"      var cy = 2 * points[1].y - (points[0].y + points[2].y) / 2;\n",
	"      s.browShape.setAttribute('d', 'M ' + number(points[0].x) + ' ' +\n",
	"        number(points[0].y) + ' Q ' + number(cx) + ' ' + number(cy) + ' ' +\n",
	"        number(points[2].x) + ' ' + number(points[2].y));\n",
	"    }\n",
	"\n",
	"    /* A quadratic curve from a to b passing through (0, middle). */\n",
	"    function lipPath(a, b, middle) {\n",
	"      var cy = 2 * middle - (a.y + b.y) / 2;\n",
	"      return 'M ' + number(a.x) + ' ' + number(a.y) + ' Q 0 ' + number(cy) +\n",
	"        ' ' + number(b.x) + ' ' + number(b.y);\n",
	"    }\n",
	"\n",
	"    /* Opens the jaw, stretches and raises the corners of the mouth. */\n",
	"    function drawMouth(frame) {\n",
	"      var jaw = Math.max(0, value(3, frame) / 1024 * MNS);\n",
	"      var corners = {};\n",
	"      Object.keys(SIDES).forEach(function (side) {\n",
	"        var s = SIDES[side];\n",
	"        var out = value(s.stretch, frame) / 1024 * MW;\n",
	"        var up = value(s.corner, frame) / 1024 * MNS;\n",
	"        corners[side] = { x: (s.x > 0 ? 1 : -1) * (MW / 2 + out),\n",
	"                          y: MOUTH_Y - up + 0.35 * jaw };\n",
	"      });\n",
	"      var upper = MOUTH_Y;\n",
	"      var lower = MOUTH_Y + jaw;\n",
	"      parts.upperLip.setAttribute('d', lipPath(corners.right, corners.left, upper));\n",
	"      parts.lowerLip.setAttribute('d', lipPath(corners.right, corners.left, lower));\n",
	"      parts.mouthInside.setAttribute('cy', number((upper + lower) / 2));\n",
	"      parts.mouthInside.setAttribute('rx',\n",
	"        number(0.4 * (corners.left.x - corners.right.x)));\n",
	"      parts.mouthInside.setAttribute('ry', number(jaw / 2));\n",
	"    }\n",
	"\n",
	"    /* The index of the action playing in frame (binary search). */\n",
	"    function actionIndex(frame) {\n",
	"      var low = 0, high = data.actions.length - 1, found = -1;\n",
	"      while (low <= high) {\n",
	"        var middle = (low + high) >> 1;\n",
	"        if (data.actions[middle][0] <= frame) {\n",
	"          found = middle;\n",
	"          low = middle + 1;\n",
	"        } else {\n",
	"          high = middle - 1;\n",
	"        }\n",
	"      }\n",
	"      return found;\n",
	"    }\n",
	"\n",
	"    /* Draws frame and updates the readouts. */\n",
	"    function render(frame) {\n",
	"      current = frame;\n",
	"      drawHead(frame);\n",
	"      drawEye(SIDES.left, frame);\n",
	"      drawEye(SIDES.right, frame);\n",
	"      drawBrow(SIDES.left, frame);\n",
	"      drawBrow(SIDES.right, frame);\n",
	"      drawMouth(frame);\n",
	"      parts.slider.value = String(frame);\n",
	"      parts.frame.textContent = (first + frame) + ' / ' + (first + data.frames - 1);\n",
	"      parts.time.textContent = clock((first + frame) / data.fps) + ' / ' + clock(duration);\n",
	"      if (parts.action !== null) {\n",
	"        var index = actionIndex(frame);\n",
	"        var action = index < 0 ? null : data.actions[index];\n",
	"        parts.action.textContent = action === null ? '(not known for a FAP file)'\n",
	"          : action[1] + (action[2] ? ' (' + action[2] + ')' : '');\n",
	"      }\n",
	"    }\n",
	"\n",
	"    /* Playback follows the clock: the frame shown is the one due now, so the\n",
	"       animation keeps its frame rate even when drawing falls behind. */\n",
	"    var playing = false;\n",
	"    var startTime = 0, startFrame = 0;\n",
	"    var stats = { shown: 0, skipped: 0, seconds: 0 };\n",
	"\n",
	"    function tick(now) {\n",
	"      if (!playing) return;\n",
	"      /* The first callback may carry a time from just before play(). */\n",
	"      var elapsed = Math.max(0, now - startTime);\n",
	"      var due = startFrame + Math.floor(elapsed * data.fps / 1000);\n",
	"      if (due >= data.frames) {\n",
	"        render(data.frames - 1);\n",
	"        pause();\n",
	"        return;\n",
	"      }\n",
	"      if (due !== current) {\n",
	"        if (due > current + 1) stats.skipped += due - current - 1;\n",
	"        stats.shown++;\n",
	"        render(due);\n",
	"      }\n",
	"      stats.seconds = elapsed / 1000;\n",
	"      window.requestAnimationFrame(tick);\n",
	"    }\n",
	"\n",
	"    function play() {\n",
	"      if (playing) return;\n",
	"      if (current >= data.frames - 1) render(0);\n",
	"      playing = true;\n",
	"      startTime = window.performance.now();\n",
	"      startFrame = current;\n",
	"      stats = { shown: 0, skipped: 0, seconds: 0 };\n",
	"      parts.play.textContent = parts.play.getAttribute('data-pause') || 'Pause';\n",
	"      window.requestAnimationFrame(tick);\n",
	"    }\n",
	"\n",
	"    function pause() {\n",
	"      playing = false;\n",
	"      parts.play.textContent = parts.play.getAttribute('data-play') || 'Play';\n",
	"    }\n",
	"\n",
	"    function seek(frame) {\n",
	"      var n = Math.max(0, Math.min(data.frames - 1, Math.floor(Number(frame) || 0)));\n",
	"      pause();\n",
	"      render(n);\n",
	"      return n;\n",
	"    }\n",
	"\n",
	"    /* Keys belong to the player unless another control has the focus (a\n",
	"       study's answers take their own keys). */\n",
	"    function ownsKeys(target) {\n",
	"      return !target || target === document.body ||\n",
	"        target === document.documentElement || target === parts.play ||\n",
	"        target === parts.slider;\n",
	"    }\n",
	"\n",
	"    parts.slider.addEventListener('input', function () {\n",
	"      seek(parts.slider.value);\n",
	"    });\n",
	"    parts.play.addEventListener('click', function () {\n",
	"      if (playing) pause(); else play();\n",
	"    });\n",
	"    document.addEventListener('keydown', function (event) {\n",
	"      if (!ownsKeys(event.target)) return;\n",
	"      var step = event.shiftKey ? data.fps : 1;\n",
	"      if (event.key === ' ' || event.key === 'Spacebar') {\n",
	"        if (playing) pause(); else play();\n",
	"      } else if (event.key === 'ArrowRight') {\n",
	"        seek(current + step);\n",
	"      } else if (event.key === 'ArrowLeft') {\n",
	"        seek(current - step);\n",
	"      } else if (event.key === 'Home') {\n",
	"        seek(0);\n",
	"      } else if (event.key === 'End') {\n",
	"        seek(data.frames - 1);\n",
	"      } else {\n",
	"        return;\n",
	"      }\n",
	"      event.preventDefault();\n",
	"    });\n",
	"    /* A focused button would also take space's keyup as a click. */\n",
	"    document.addEventListener('keyup', function (event) {\n",
	"      if (event.key === ' ' && ownsKeys(event.target)) event.preventDefault();\n",
	"    });\n",
	"\n",
	"    /* A point of an element's own coordinates, on screen (CSS pixels). */\n",
	"    function onScreen(shape, x, y) {\n",
	"      var m = shape.getScreenCTM();\n",
	"      return { x: m.a * x + m.c * y + m.e, y: m.b * x + m.d * y + m.f };\n",
	"    }\n",
	"\n",
	"    function centre(shape) {\n",
	"      var box = shape.getBoundingClientRect();\n",
	"      return { x: box.left + box.width / 2, y: box.top + box.height / 2 };\n",
	"    }\n",
	"\n",
	"    /* Where the face's parts are on screen now. */\n",
	"    function measure() {\n",
	"      var result = { frame: current, pupils: {}, sockets: {}, lidGap: {},\n",
	"                     pupilRadius: {} };\n",
	"      Object.keys(SIDES).forEach(function (side) {\n",
	"        var s = SIDES[side];\n",
	"        result.pupils[side] = centre(s.pupilShape);\n",
	"        result.sockets[side] = onScreen(s.sclera, s.x, s.y);\n",
	"        var upper = Number(s.upperLid.getAttribute('y')) +\n",
	"          Number(s.upperLid.getAttribute('height'));\n",
	"        var lower = Number(s.lowerLid.getAttribute('y'));\n",
	"        var top = onScreen(s.upperLid, s.x, upper);\n",
	"        var bottom = onScreen(s.lowerLid, s.x, lower);\n",
	"        result.lidGap[side] = Math.sqrt(Math.pow(bottom.x - top.x, 2) +\n",
	"                                        Math.pow(bottom.y - top.y, 2));\n",
	"        result.pupilRadius[side] = s.pupilShape.getBoundingClientRect().width / 2;\n",
	"      });\n",
	"      var m = parts.mouthInside.getScreenCTM();\n",
	"      var scale = Math.sqrt(Math.abs(m.a * m.d - m.b * m.c));\n",
	"      result.mouthOpening = 2 * Number(parts.mouthInside.getAttribute('ry')) * scale;\n",
	"      result.head = onScreen(parts.features, 0, 0);\n",
	"      return result;\n",
	"    }\n",
	"\n",
	"    /* Draws count frames back to back, each laid out, and returns how many\n",
	"       frames per second the page can draw. */\n",
	"    function benchmark(count) {\n",
	"      var start = window.performance.now();\n",
	"      for (var i = 0; i < count; i++) {\n",
	"        render(i % data.frames);\n",
	"        parts.mouthInside.getBoundingClientRect();\n",
	"      }\n",
	"      var seconds = (window.performance.now() - start) / 1000;\n",
	"      return count / Math.max(seconds, 1e-6);\n",
	"    }\n",
	"\n",
	"    var api = {\n",
	"      ignored: ignored,\n",
	"      seek: seek,\n",
	"      play: play,\n",
	"      pause: pause,\n",
	"      playing: function () { return playing; },\n",
	"      frame: function () { return current; },\n",
	"      value: value,\n",
	"      action: function () {\n",
	"        var index = actionIndex(current);\n",
	"        return index < 0 ? null : data.actions[index][1];\n",
	"      },\n",
	"      measure: measure,\n",
	"      stats: function () {\n",
	"        return { shown: stats.shown, skipped: stats.skipped,\n",
	"                 seconds: stats.seconds,\n",
	"                 fps: stats.seconds > 0 ? stats.shown / stats.seconds : 0 };\n",
	"      },\n",
	"      benchmark: benchmark,\n",
	"      load: load\n",
	"    };\n",
	"\n",
	"    /* Shows another animation from its first frame, paused. */\n",
	"    function load(next) {\n",
	"      pause();\n",
	"      data = next;\n",
	"      channels = [];\n",
	"      constants = [];\n",
	"      for (var fap = 0; fap <= FAP_COUNT; fap++) {\n",
	"        channels.push(null);\n",
	"        constants.push(0);\n",
	"      }\n",
	"      Object.keys(data.constant).forEach(function (key) {\n",
	"        constants[parseInt(key, 10)] = data.constant[key];\n",
	"      });\n",
	"      data.channels.forEach(function (channel) {\n",
	"        channels[channel.fap] = decodeChannel(channel.data, data.frames,\n",
	"                                              channel.scale);\n",
	"      });\n",
	"      ignored.forEach(function (fap) {\n",
	"        channels[fap] = null;\n",
	"        constants[fap] = 0;\n",
	"      });\n",
	"      first = data.first || 0;\n",
	"      duration = (first + data.frames) / data.fps;\n",
	"      parts.slider.max = String(data.frames - 1);\n",
	"      api.name = data.name;\n",
	"      api.fps = data.fps;\n",
	"      api.frameCount = data.frames;\n",
	"      api.firstFrame = first;\n",
	"      render(0);\n",
	"      return api;\n",
	"    }\n",
	"\n",
	"    return load(initial);\n",
	"  };\n",
	"}());\n",
	NULL,
};

/* Appends every line of a NULL-terminated array. */
static void append_lines(struct strbuf *html, const char *const *lines)
{
	for (size_t i = 0; lines[i]; i++)
		strbuf_append(html, lines[i]);
}

/* True when FAP fap takes more than one value over the animation. */
static bool channel_moves(const struct view_timeline *timeline, int fap)
{
	const int32_t *values = timeline->faps[fap];
	for (long frame = 1; frame < timeline->frame_count; frame++)
		if (values[frame] != values[0])
			return true;
	return false;
}

/* The whole number the channel's values are divided by to fit Int16. */
static long channel_scale(const struct view_timeline *timeline, int fap)
{
	int64_t largest = 0;
	for (long frame = 0; frame < timeline->frame_count; frame++) {
		int64_t value = timeline->faps[fap][frame];
		if (value < 0)
			value = -value;
		if (value > largest)
			largest = value;
	}
	return largest <= 32767 ? 1 : (long)((largest + 32766) / 32767);
}

/* Appends one moving channel as { fap, scale, data } with its values
 * divided by the scale (rounded) as base64 of little-endian Int16. */
static void append_channel(const struct view_timeline *timeline, int fap,
			   struct strbuf *html)
{
	long scale = channel_scale(timeline, fap);
	size_t count = (size_t)timeline->frame_count;
	unsigned char *bytes = xmalloc(2 * count);
	for (size_t frame = 0; frame < count; frame++) {
		double scaled = (double)timeline->faps[fap][frame] / (double)scale;
		long stored = lround(scaled);
		if (stored > 32767)
			stored = 32767;
		if (stored < -32768)
			stored = -32768;
		uint16_t bits = (uint16_t)(int16_t)stored;
		bytes[2 * frame] = (unsigned char)(bits & 0xFF);
		bytes[2 * frame + 1] = (unsigned char)(bits >> 8);
	}
	strbuf_printf(html, "{\"fap\":%d,\"scale\":%ld,\"data\":\"", fap, scale);
	view_append_base64(html, bytes, 2 * count);
	strbuf_append(html, "\"}");
	free(bytes);
}

void view_player_data(const struct view_timeline *timeline, bool with_actions,
		      struct strbuf *html)
{
	strbuf_append(html, "{\n\"name\":");
	view_append_script_string(html, with_actions ? timeline->name : "");
	strbuf_printf(html, ",\n\"fps\":%d,\n\"frames\":%ld,\n\"first\":%ld,\n"
		      "\"constant\":{", timeline->fps, timeline->frame_count,
		      timeline->first_frame);
	bool first = true;
	for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++) {
		if (timeline->faps[fap] == NULL || channel_moves(timeline, fap))
			continue;
		strbuf_printf(html, "%s\"%d\":%ld", first ? "" : ",", fap,
			      (long)timeline->faps[fap][0]);
		first = false;
	}
	strbuf_append(html, "},\n\"channels\":[");
	first = true;
	for (int fap = 1; fap <= VIEW_FAP_COUNT; fap++) {
		if (timeline->faps[fap] == NULL || !channel_moves(timeline, fap))
			continue;
		strbuf_append(html, first ? "\n" : ",\n");
		append_channel(timeline, fap, html);
		first = false;
	}
	strbuf_append(html, "],\n\"actions\":[");
	for (size_t i = 0; with_actions && i < timeline->band_count; i++) {
		const struct view_band *band = &timeline->bands[i];
		strbuf_printf(html, "%s[%ld,", i ? ",\n" : "\n", band->first_frame);
		view_append_script_string(html, band->action);
		strbuf_append_char(html, ',');
		view_append_script_string(html, band->behaviour);
		strbuf_append_char(html, ']');
	}
	strbuf_append(html, "]\n}");
}

void view_player_style(struct strbuf *html)
{
	append_lines(html, player_style);
}

/* Appends text between before and after, escaped. */
static void append_word(struct strbuf *html, const char *before, const char *text,
			const char *after)
{
	strbuf_append(html, before);
	view_append_escaped(html, text);
	strbuf_append(html, after);
}

void view_player_markup(struct strbuf *html, bool with_action,
			const struct view_player_words *words)
{
	const struct view_player_words *w = words ? words : &english_words;
	append_word(html, "<svg id=\"face\" xmlns=\"http://www.w3.org/2000/svg\" "
			  "viewBox=\"-200 -235 400 470\" width=\"400\" height=\"470\" "
			  "role=\"img\" aria-label=\"", w->face, "\">\n");
	append_lines(html, player_face);
	strbuf_append(html, "<div class=\"controls\">\n<button id=\"play\" type=\"button\"");
	if (words) {
		append_word(html, " data-play=\"", w->play, "\"");
		append_word(html, " data-pause=\"", w->pause, "\"");
	}
	append_word(html, ">", w->play, "</button>\n");
	append_word(html, "<input id=\"slider\" type=\"range\" min=\"0\" max=\"0\" "
			  "value=\"0\" step=\"1\" aria-label=\"", w->frame, "\"/>\n");
	strbuf_append(html, "</div>\n<dl class=\"readouts\">\n");
	append_word(html, "<dt>", w->frame, "</dt><dd id=\"frame-readout\">0</dd>\n");
	append_word(html, "<dt>", w->time, "</dt><dd id=\"time-readout\">0:00.000</dd>\n");
	if (with_action)
		strbuf_append(html, action_readout);
	strbuf_append(html, "</dl>\n");
	append_word(html, "<p class=\"keys\">", w->keys, "</p>\n");
}

void view_player_script(struct strbuf *html)
{
	append_lines(html, player_script);
}

void view_preview_html(const struct view_timeline *timeline,
		       struct strbuf *html)
{
	append_lines(html, page_head);
	strbuf_append(html, "<title>");
	view_append_escaped(html, timeline->name);
	strbuf_append(html, " \xE2\x80\x94 olhar preview</title>\n");
	append_lines(html, page_style_open);
	view_player_style(html);
	append_lines(html, page_style_close);
	strbuf_append(html, "<h1>");
	view_append_escaped(html, timeline->name);
	if (timeline->first_frame > 0 || timeline->last_frame >= 0)
		strbuf_printf(html, ", frames %ld to %ld", timeline->first_frame,
			      timeline->first_frame + timeline->frame_count - 1);
	strbuf_printf(html, "</h1>\n");
	view_player_markup(html, true, NULL);
	strbuf_append(html, "<noscript><p>This preview needs JavaScript to play.</p></noscript>\n"
			    "</main>\n");
	strbuf_append(html, "<script>//<![CDATA[\nwindow.OLHAR_PREVIEW_DATA = ");
	view_player_data(timeline, true, html);
	strbuf_append(html, ";\n//]]></script>\n<script>//<![CDATA[\n");
	view_player_script(html);
	strbuf_append(html, "window.olharPreview = window.olharPlayer(window.OLHAR_PREVIEW_DATA);\n"
			    "//]]></script>\n</body>\n</html>\n");
}
