#!/bin/sh
# Prints the library version from lib/include/afm/common.h.
h=$(dirname "$0")/../lib/include/afm/common.h
printf '%s.%s.%s\n' $(sed -n 's/^#define AFM_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$/\2/p' "$h")
