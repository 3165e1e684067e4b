#!/usr/bin/env bash
# No file in services/ is longer than 300 lines (the services wing stays thin:
# logic goes into pure classes in their own files).
set -u
root="$1"
limit=300
fail=0
while IFS= read -r f; do
  n=$(wc -l < "$f")
  if [ "$n" -gt "$limit" ]; then
    echo "FAIL ${f#"$root"/}: $n lines (limit $limit)"
    fail=1
  fi
done < <(find "$root/services" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.txt' \))
[ $fail -eq 0 ] && echo "every file in services/ has at most $limit lines"
exit $fail
