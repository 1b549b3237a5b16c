#!/bin/sh
# Runs a command and prints "exit=N <its output>", so CTest can check code and message together.
out=$("$@" 2>&1)
rc=$?
printf 'exit=%s %s\n' "$rc" "$out"
exit 0
