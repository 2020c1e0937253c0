#!/bin/sh
# Runs every benchmark program in BENCH_DIR, each against its raw baseline,
# and prints the table of DESIGN.md §10, also written to OUTPUT.
#
# A benchmark program is bench/bench_NAME.c. It is run as
#   bench_NAME WORK_DIR
# with $OLHAR_BIN naming the olhar binary, may print anything, and reports
# each measured row as one line of tab-separated fields:
#   ROW  work  olhar  baseline  ratio  target  verdict
# (verdict "ok" or "MISSED").
# Usage: bench/run.sh BENCH_DIR WORK_DIR OUTPUT.md
set -eu
bench_dir=$1
work_dir=$2
output=$3
mkdir -p "$work_dir"
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for program in "$bench_dir"/bench_*; do
	[ -x "$program" ] || continue
	name=$(basename "$program")
	echo "== $name" >&2
	mkdir -p "$work_dir/$name"
	"$program" "$work_dir/$name" | tee /dev/stderr | grep '^ROW	' >>"$rows" || {
		echo "bench: $name failed" >&2
		exit 1
	}
done
table() {
	echo "| work | olhar | baseline | ratio | target | verdict |"
	echo "| --- | --- | --- | --- | --- | --- |"
	cut -f2- "$rows" | awk -F '\t' '{ printf "| %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6 }'
}
{
	echo "# Performance"
	echo
	echo "Measured by \`make bench\` on $(date -u +%Y-%m-%d), $(nproc) cores,"
	echo "$(uname -sm). Each row runs olhar and its raw baseline in the same run;"
	echo "the ratio is what DESIGN.md §10 sets a target for."
	echo
	table
} >"$output.tmp"
mv "$output.tmp" "$output"
table
