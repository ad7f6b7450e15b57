#!/bin/bash
# The input errors of `btwsim modes` in tests/cli/errors.tsv (see errors.sh).
exec bash "$(dirname "$0")/errors.sh" "$1" "$2" modes
