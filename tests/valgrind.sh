#!/bin/sh
# Runs the typical commands of an annotation project under valgrind's
# memcheck, on a fresh database in a scratch folder: init, film add,
# import, add/edit/rm/restore, export (CSV, JSON, ELAN), suggest, compile, coverage, agreement, gdl
# check/import/export, generate, plot, preview, render (alone and beside
# a clip), db check/backup/stats,
# study make (English and pt-BR)/import/report/export,
# and a few refusals. Fails on any memory error or definite leak, and on
# a command that does not end with the status it should.
# Usage: tests/valgrind.sh path/to/olhar SOURCE_DIR   (make valgrind)
set -u
olhar=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
db="$work/project.db"
failures=0
count=0

# check STATUS ARGUMENT...: runs olhar --db DB ARGUMENT... under memcheck.
check() {
	expected=$1
	shift
	count=$((count + 1))
	valgrind --quiet --error-exitcode=99 --leak-check=full \
		--show-leak-kinds=definite --errors-for-leak-kinds=definite \
		--log-file="$work/valgrind.log" \
		"$olhar" --db "$db" "$@" >"$work/out" 2>"$work/err" </dev/null
	status=$?
	if [ "$status" -eq 99 ] || [ -s "$work/valgrind.log" ]; then
		echo "valgrind: olhar $*: memory errors or leaks:" >&2
		cat "$work/valgrind.log" >&2
		failures=$((failures + 1))
	elif [ "$status" -ne "$expected" ]; then
		echo "valgrind: olhar $*: exit $status, expected $expected" >&2
		cat "$work/err" >&2
		failures=$((failures + 1))
	fi
}

story="$work/story.gdl"
cat >"$story" <<'STORYBOARD'
Storyboard = {
  { "default", "talking", 60 },
  { "shame", 40 },
  { "lookTo", "up", 17.0, 20 },
}
STORYBOARD

check 0 db init
check 0 film add "The Incredibles" --year 2004 --studio Pixar --style cartoon-human
check 0 film add "Ice Age" --year 2002 --style cartoon-nonhuman
check 0 film add "Ice Age: The Meltdown" --year 2006 --style cartoon-nonhuman
check 0 annotate import "$source/tests/fixtures/compile/table_6_2.csv"
check 0 annotate add --film "Ice Age" --start 00:13:05 --end 00:13:06 \
	--emotion Arrogância --annotator ana --role talking eyes.direction=up \
	--notes "ironic"
check 0 annotate edit 17 eyes.direction=up-left
check 0 annotate rm 17
check 0 annotate restore 17
check 0 annotate history 17
check 0 annotate list
check 0 annotate export -o "$work/export.csv"
check 0 annotate export --format json -o "$work/export.json"
check 0 annotate export --format eaf --film "Ice Age" -o "$work/ice.eaf"
# Read whole, then refused: its uuids are in the database already.
check 1 annotate import "$work/ice.eaf" --film "Ice Age"
printf 'frame, timestamp, confidence, success, AU01_r, AU45_r, gaze_angle_x, gaze_angle_y, pose_Rx\n1, 0, 0.9, 1, 1.5, 0, 0.2, 0, 0\n2, 0.04, 0.9, 1, 1.5, 2, 0.3, 0, 0\n3, 0.08, 0.2, 1, 0, 0, 0, 0, 0\n' >"$work/openface.csv"
check 0 annotate suggest --openface "$work/openface.csv" --start 0:00 --end 0:01
check 0 compile --out-dir "$work/gdl"
check 0 coverage
check 0 coverage --format html
check 0 agreement
check 0 gdl check "$source/examples/gdl/anger.gdl" "$story"
check 0 gdl import "$source/examples/gdl/sadness.gdl"
check 0 gdl export --out-dir "$work/exported"
check 0 generate "$story" -o "$work/story.fap" --trace "$work/story.csv" \
	--events "$work/events.csv"
check 0 plot "$story" -o "$work/story.svg"
check 0 plot "$work/story.csv" -o "$work/trace.svg"
check 0 preview "$story" -o "$work/story.html"
check 0 preview "$work/story.fap" --from 10 --to 50 -o "$work/part.html"
# render loads FFmpeg's libraries (olhar-render.so). Debian's libavcodec
# pulls in libhwy, whose start-up code uses rdtscp unconditionally;
# valgrind runs it only on a CPU that says it has the instruction (some
# virtual machines' do not), so the render runs are skipped where valgrind
# cannot run ffprobe itself.
if valgrind --quiet ffprobe -version >/dev/null 2>&1; then
	check 0 render "$story" --to 24 --size 320x240 --caption -o "$work/story.mp4"
	ffmpeg -v error -f lavfi -i testsrc=size=160x120:rate=25:duration=1 \
		-pix_fmt yuv420p "$work/clip.mp4"
	check 0 render "$work/story.fap" --to 24 --size 320x240 \
		--beside "$work/clip.mp4" -o "$work/side.webm"
	check 1 render "$story" --beside "$story" -o "$work/bad.mp4"
else
	echo "valgrind: FFmpeg's libraries do not run under valgrind on this CPU" \
		"(no rdtscp); render not checked" >&2
fi
check 2 render "$story" -o "$work/story.avi"
check 0 study make "$source/examples/study/thesis.gdl" -o "$work/study"
check 0 study make "$source/examples/study/thesis.gdl" -o "$work/study"
check 0 study export
check 0 db check
check 0 db backup "$work/backup.db"
check 0 db stats
# Refusals free what they allocated too.
check 1 annotate add --film "Ice Age" --start 00:00:01 --end 00:00:02 --emotion shamme
printf 'Animation = { mouth = "smile", eyelids = 3 }\n' >"$work/bad.gdl"
check 1 gdl check "$work/bad.gdl"
check 2 db check --no-such-option
check 2 plot "$story" --from 9 --to 3 -o "$work/x.svg"
check 3 generate "$work/missing.gdl"
printf '{"format": "olhar-study-answers", "version": 1, "study": "thesis"' >"$work/cut.json"
check 1 study import "$work/cut.json" "$work/cut.json"
check 1 study report
check 1 study export --study nobody
check 0 study make "$source/examples/study/tese.gdl" -o "$work/estudo"
check 0 study export --study tese --format json

if [ "$failures" -ne 0 ]; then
	echo "valgrind: $failures of $count commands failed" >&2
	exit 1
fi
echo "valgrind: $count commands, no memory error or definite leak"
