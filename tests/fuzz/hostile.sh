# Hostile world files against the real binary (`microga world`): each must
# be refused with exit 3 and one line on stderr, without reading what it
# points at, without expanding anything, and within a small, measured
# amount of memory. Time is printed, never asserted beyond a hang guard.
# usage: bash hostile.sh MICROGA_BINARY SOURCE_DIR
set -u
bin=$1
fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || fail "cannot enter $tmp"
unset MICROGA_WORLD_PATH MICROGA_MODEL_PATH GAZEBO_MODEL_PATH

gnu_time=/usr/bin/time
[ -x "$gnu_time" ] && "$gnu_time" -v true >/dev/null 2>&1 || gnu_time=""
[ -n "$gnu_time" ] || echo "note: no GNU time (/usr/bin/time -v): memory is not measured"

# refused NAME PATTERN: exit 3 within the hang guard, nothing on stdout,
# one stderr line matching PATTERN; sets rss_kb (0 when unmeasured) and ms
refused() {
  local name=$1 pattern=$2 start rc
  start=$(date +%s%N)
  if [ -n "$gnu_time" ]; then
    timeout 20 "$gnu_time" -v -o time.txt "$bin" world --world "$name" >out.txt 2>err.txt
  else
    timeout 20 "$bin" world --world "$name" >out.txt 2>err.txt
  fi
  rc=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  # GNU time reports a signalled or failed child on its own first line
  sed -i '/^Command exited with non-zero status/d' err.txt
  [ "$rc" -eq 3 ] || fail "$name: exit $rc, wanted 3 ($(head -c 300 err.txt))"
  [ -s out.txt ] && fail "$name: wrote to stdout: $(head -c 200 out.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "$name: wanted one line on stderr: $(head -c 400 err.txt)"
  grep -qE "^microga: $pattern" err.txt || fail "$name: message '$(cat err.txt)' does not match '$pattern'"
  rss_kb=0
  [ -n "$gnu_time" ] && rss_kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' time.txt)
  echo "$name: refused in ${ms} ms, max RSS ${rss_kb} kB: $(cat err.txt)"
}

# the smallest refusal, as the memory baseline (the binary and its libraries)
echo "not xml" >baseline.world
refused baseline.world "baseline\.world:1: invalid XML"
base_kb=$rss_kb
# a few MB over the baseline: nothing hostile may make the loader grow
# (ASan's quarantine keeps freed blocks, so a sanitized build gets more room)
limit_mb=8
[ -n "${MICROGA_SANITIZED:-}" ] && limit_mb=32
limit_kb=$((base_kb + limit_mb * 1024))
small() {
  [ -z "$gnu_time" ] || [ "$rss_kb" -le "$limit_kb" ] ||
    fail "$1: max RSS ${rss_kb} kB, more than $limit_mb MB over the ${base_kb} kB baseline"
}

# --- an external entity reading a local file into the start pose ---
marker="MARKER-$$-LOCAL-FILE"
printf '0 0 0 0 0 0 %s\n' "$marker" >pose.txt
cat >xxe-pose.world <<XML
<?xml version="1.0"?>
<!DOCTYPE sdf [ <!ENTITY start SYSTEM "file://$tmp/pose.txt"> ]>
<sdf version="1.6"><world name="w">
  <include><uri>model://tuktuk</uri><pose>&start;</pose></include>
</world></sdf>
XML
refused xxe-pose.world "xxe-pose\.world:2: invalid XML: <!DOCTYPE> is not allowed"
small xxe-pose.world
grep -q "$marker" out.txt err.txt && fail "xxe-pose.world: the local file's content leaked"
# the same through an external DTD and a parameter entity
cat >xxe-dtd.world <<XML
<?xml version="1.0"?>
<!DOCTYPE sdf SYSTEM "file://$tmp/pose.txt">
<sdf version="1.6"><world name="w"><include><uri>model://tuktuk</uri></include></world></sdf>
XML
refused xxe-dtd.world "xxe-dtd\.world:2: invalid XML: <!DOCTYPE> is not allowed"
grep -q "$marker" out.txt err.txt && fail "xxe-dtd.world: the local file's content leaked"
cat >xxe-param.world <<XML
<?xml version="1.0"?>
<!DOCTYPE sdf [ <!ENTITY % p SYSTEM "file://$tmp/pose.txt"> %p; ]>
<sdf version="1.6"><world name="w"/></sdf>
XML
refused xxe-param.world "xxe-param\.world:2: invalid XML: <!DOCTYPE> is not allowed"
grep -q "$marker" out.txt err.txt && fail "xxe-param.world: the local file's content leaked"
# XInclude is never processed: the pose stays empty, the file unread
cat >xinclude.world <<XML
<?xml version="1.0"?>
<sdf version="1.6" xmlns:xi="http://www.w3.org/2001/XInclude"><world name="w">
  <include><uri>model://tuktuk</uri>
    <pose><xi:include href="$tmp/pose.txt" parse="text"/></pose></include>
</world></sdf>
XML
refused xinclude.world "xinclude\.world:4: <pose> needs 6 values, found 0"
grep -q "$marker" out.txt err.txt && fail "xinclude.world: the local file's content leaked"

# --- billion laughs: ten levels of ten, 10^10 "lol"s if expanded ---
{
  echo '<?xml version="1.0"?>'
  echo '<!DOCTYPE lolz ['
  echo ' <!ENTITY lol0 "lol">'
  for i in 1 2 3 4 5 6 7 8 9; do
    p=$((i - 1))
    echo " <!ENTITY lol$i \"&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;&lol$p;\">"
  done
  echo ']>'
  echo '<sdf version="1.6"><world name="w"><include><uri>model://tuktuk</uri><pose>&lol9;</pose></include></world></sdf>'
} >laughs.world
refused laughs.world "laughs\.world:2: invalid XML: <!DOCTYPE> is not allowed"
small laughs.world

# --- 100 MB (sparse, costs no disk): refused by its size, never read ---
truncate -s 100M huge.world
refused huge.world "huge\.world: file too large \(104857600 bytes"
small huge.world
# a well-formed start followed by 100 MB: still refused before reading
{ echo '<sdf version="1.6"><world name="w">'; } >huge2.world
truncate -s 100M huge2.world
refused huge2.world "huge2\.world: file too large \(104857600 bytes"
small huge2.world

# --- 100k nested elements: libxml2's depth limit, a clean refusal ---
python3 - <<'PY' || fail "cannot write the nested files"
depth = 100000
head = '<sdf version="1.6"><world name="w">'
with open("deep.world", "w") as f:
    f.write(head + '<model name="m">' * depth + '</model>' * depth + '</world></sdf>\n')
with open("deep-open.world", "w") as f:  # never closed
    f.write(head + '<a>' * depth)
PY
refused deep.world "deep\.world:1: invalid XML: elements nest too deeply \(limit 256 levels\)"
small deep.world
refused deep-open.world "deep-open\.world:1: invalid XML: elements nest too deeply"
small deep-open.world

# --- libxml2's extra detail lines fold into one (found by fuzzing) ---
printf '<\377\377\177\000' >badutf8.world
refused badutf8.world "badutf8\.world:1: invalid XML: Input is not proper UTF-8"
# libxml2's encoding layer would print to stderr on its own (found by fuzzing)
printf '<?xml version="1.0" encoding="EUC-JP"?><sdf>\217\377\377</sdf>' >euc.world
refused euc.world "euc\.world:1: invalid XML: "
# quoted file text that spans lines stays on one line (found by fuzzing)
printf '<sdf version="1.6"><world name="w"><include><uri>mo<a/>\n  del://x</uri></include></world></sdf>\n' >uri.world
refused uri.world "uri\.world:1: unsupported URI 'mo   del://x'"
echo "all hostile worlds refused"
