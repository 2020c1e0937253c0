#!/bin/sh
# Writes olhar's man page from the command table's own help texts, so the
# page says what the binary does. `make man` runs it into docs/olhar.1;
# tests/test_cli.c checks the committed page matches the binary.
# Usage: mk/manpage.sh path/to/olhar > docs/olhar.1
set -eu
olhar=$1
version=$("$olhar" --version | sed 's/^olhar //')

# Makes text safe for roff: backslashes, and lines starting with . or '.
roff_text() {
	sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"
}

cat <<HEAD
.TH OLHAR 1 "" "olhar $version" "User Commands"
.SH NAME
olhar \\- log, compile and generate the gaze of virtual characters
.SH SYNOPSIS
.B olhar
.RB [ \\-\\-db
.IR PATH ]
.I COMMAND
.RI [ ARGS ]
.br
.B olhar help
.RI [ COMMAND ]
.br
.B olhar \\-\\-version
.SH DESCRIPTION
olhar is a toolkit for people who study and author the gaze of virtual
characters. Researchers log what a film character's eyes, lids, brows and
head do in a scene, with the character's affective state, in an SQLite
database; olhar compiles those observations into a behavioural database of
gaze expressions written in the Gaze Description Language (GDL), reports
what it covers and how far annotators agree, and generates MPEG\\-4 facial
animation (FAP files) whose eyes move after Lee, Badler and Badler's
statistical model, bent by the affective behaviours the observations call
for.
.PP
The database is
.I PATH
of
.BR \\-\\-db ,
else
.BR \$OLHAR_DB ,
else
.IR ./olhar.db .
Data goes to standard output, messages to standard error as
.RI "olhar: " message .
Files olhar writes are written to a temporary name and renamed, so an
interrupted run never leaves half a file.
.SH COMMANDS
HEAD

"$olhar" help | sed -n 's/^  \([a-z][a-z]*\( [a-z][a-z]*\)\{0,1\}\)   *.*/\1/p' |
while read -r command; do
	# shellcheck disable=SC2086
	help=$("$olhar" $command --help)
	echo ".SS $command"
	echo "$help" | sed -n '1s/^usage: //p' | roff_text | sed 's/^/.B /'
	echo ".PP"
	echo ".nf"
	echo "$help" | sed '1,2d' | roff_text
	echo ".fi"
done

cat <<'TAIL'
.SH ENVIRONMENT
.TP
.B OLHAR_DB
the database used when
.B \-\-db
is not given.
.TP
.B NO_COLOR
when set, olhar writes no colour.
.SH EXIT STATUS
.TP
.B 0
success
.TP
.B 1
invalid input, or a check that failed
.TP
.B 2
a usage error
.TP
.B 3
an I/O or database failure
.SH FILES
.TP
.I ./olhar.db
the default database (SQLite, with
.I olhar.db\-wal
and
.I olhar.db\-shm
beside it while in use).
.SH SEE ALSO
.BR sqlite3 (1),
.BR lua (1).
The project's documentation: docs/schema.md (the database), docs/gdl.md
(the Gaze Description Language), docs/compile.md (the compiler),
docs/generate.md (the generator and the FAP format), docs/view.md (plots
and the face player), docs/performance.md.
TAIL
