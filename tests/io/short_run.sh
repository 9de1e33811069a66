#!/bin/sh
# The output the ParaView and xarray tests read: the default case for 0.1 periods with a field
# file every 0.05, run in two legs (the second a restart), so fields.xmf is the one rebuilt
# after a restart. Usage: short_run.sh WINGLBM INPUT DIR MPIEXEC [FLAGS...]
set -e
winglbm=$1 input=$2 dir=$3
shift 3
rm -rf "$dir"
"$@" -np 2 "$winglbm" run "$input" --out "$dir" --set time.periods=0.05 \
  --set output.fields_every_periods=0.05 --set output.checkpoint_every_steps=90
"$@" -np 2 "$winglbm" run "$input" --out "$dir" --set time.periods=0.1 \
  --set output.fields_every_periods=0.05 --set output.checkpoint_every_steps=90 --restart latest
