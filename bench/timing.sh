# Shared by the bench scripts (sourced): the median of numbers on stdin,
# the wall time of a command, and a number from a map file's stats.
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
seconds() { local s=$(date +%s.%N); "$@" >/dev/null 2>&1; echo "$(date +%s.%N) - $s" | bc -l; }
stat() { grep -o "\"$1\": [-0-9.e+]*" "$2" | head -n 1 | awk '{print $2}'; }
