#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang + ASan + UBSan, in build-fuzz/) and runs each for
# a bounded time. Exits non-zero if any target finds a crash, a sanitizer report, a leak, a
# timeout (an input taking > 10 s) or runs out of memory (> 4 GB). See docs/fuzzing.md.
#   tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]      default: 60 s each, every target
#   tools/fuzz.sh 12                                     what CI runs (about 60 s in all)
#   tools/fuzz.sh 3600 fuzz_mesh_ply                     one target for an hour
# FUZZ_SEED=N fixes libFuzzer's random seed (CI uses 1), so a run repeats the same
# mutations: what it finds, the next run on the same code finds again. Without it each run
# explores afresh (local runs). Extra libFuzzer flags go in FUZZ_FLAGS, e.g.
# FUZZ_FLAGS="-jobs=2 -workers=2";
# FUZZ_SKIP_BUILD=1 runs the targets as last built (to run several tools/fuzz.sh at once).
# The corpus of each target lives in build-fuzz/corpus/<target>/ and keeps growing across
# local runs; it is seeded from fuzz/seeds/, the JSON examples of the docs and Debian's
# assimp-testmodels (/usr/share/assimp/models, read in place). Findings (the inputs that
# failed) are saved to build-fuzz/findings/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
all_targets=(fuzz_scene fuzz_mesh_obj fuzz_mesh_ply fuzz_mesh_gltf fuzz_mesh_glb)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")

# clang 14 with its sanitizer and libFuzzer runtimes, plus what the library builds against
# (the same as tools/setup.sh installs, less the test and benchmark libraries).
packages=(clang libclang-rt-14-dev cmake ninja-build pkg-config libembree-dev libtbb-dev
  libopenexr-dev libstb-dev nlohmann-json3-dev libfmt-dev libassimp-dev assimp-testmodels)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "adaptrace fuzz: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}" >&2
fi

build_dir=build-fuzz
build_start=$SECONDS
if [ "${FUZZ_SKIP_BUILD:-}" != 1 ]; then  # 1: use the targets as built (for parallel runs)
  if [ ! -f "$build_dir/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DADAPTRACE_FUZZ=ON >&2
  fi
  cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}" gltf_embed >&2
  echo "adaptrace fuzz: build took $((SECONDS - build_start)) s" >&2
fi

models=/usr/share/assimp/models
max_seed_bytes=65536  # larger models only slow the fuzzer down

# Copies the JSON code blocks of the docs into $1, each as a scene file ("key": {...}
# fragments wrapped in braces).
docs_json_blocks() {
  awk -v out="$1" '
    /^```json/ { n++; file = sprintf("%s/docs-%s-%d.json", out, FILENAME_BASE, n); text = ""; inside = 1; next }
    /^```/ && inside { inside = 0; if (text !~ /^[[:space:]]*\{/) text = "{\n" text "}\n"; printf "%s", text > file; close(file); next }
    inside { text = text $0 "\n" }
  ' FILENAME_BASE="$(basename "$2" .md)" "$2"
}

seed_corpus() {
  local target=$1 corpus=$2 format
  mkdir -p "$corpus"
  case $target in
    fuzz_scene)
      cp fuzz/seeds/scene/* tests/data/scenes/*.json "$corpus"/
      for doc in docs/*.md; do docs_json_blocks "$corpus" "$doc"; done
      ;;
    fuzz_mesh_*)
      format=${target#fuzz_mesh_}
      cp fuzz/seeds/"$format"/* "$corpus"/
      if [ -d "$models" ]; then
        # Named by path so that models with the same file name do not overwrite each other.
        # .gltf models get their buffer files embedded, since the fuzzer sees one file.
        find "$models" -type f -iname "*.$format" -size -$((max_seed_bytes + 1))c -print0 |
          while IFS= read -r -d '' model; do
            seed="$corpus/assimp-$(echo "${model#"$models"/}" | tr '/ ' '__')"
            if [ "$format" != gltf ] || ! "$build_dir/fuzz/gltf_embed" "$model" "$seed" 2>/dev/null ||
              [ "$(wc -c <"$seed")" -gt "$max_seed_bytes" ]; then
              cp "$model" "$seed"
            fi
          done
      fi
      ;;
  esac
}

dict_of() {
  case $1 in
    fuzz_scene) echo fuzz/dict/scene.dict ;;
    fuzz_mesh_obj) echo fuzz/dict/obj.dict ;;
    fuzz_mesh_ply) echo fuzz/dict/ply.dict ;;
    fuzz_mesh_gltf | fuzz_mesh_glb) echo fuzz/dict/gltf.dict ;;
  esac
}

# libFuzzer flags of one target.
target_flags() {
  case $1 in
    # assimp's OBJ and PLY importers leak on most malformed files (known and suppressed,
    # docs/fuzzing.md). libFuzzer ran each such input again and scanned the heap for leaks,
    # which took over half of the PLY target's time. LeakSanitizer still checks the whole run
    # when it ends (a leak of adaptrace's own fails the run), without naming the input: replay
    # the corpus with -runs=0 to find it.
    fuzz_mesh_obj | fuzz_mesh_ply) echo -detect_leaks=0 ;;
  esac
}

# ASan options added for one target.
target_asan_options() {
  case $1 in
    # ASan keeps freed memory in a 256 MB quarantine before reusing it, so the PLY target's
    # allocations kept landing on fresh pages, and page faults are slow in a VM: 16 MB
    # doubled its executions (docs/fuzzing.md). A use after free is still caught while the
    # memory is among the last 16 MB freed, many inputs' worth.
    fuzz_mesh_obj | fuzz_mesh_ply) echo :quarantine_size_mb=16 ;;
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
# Leaks inside libassimp itself are known and not ours to fix (docs/fuzzing.md).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan_suppressions.txt:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=()
summary=()
fuzz_start=$SECONDS
for target in "${targets[@]}"; do
  corpus=$build_dir/corpus/$target
  findings=$build_dir/findings/$target
  log=$build_dir/logs/$target.log
  mkdir -p "$findings" "$(dirname "$log")"
  seed_corpus "$target" "$corpus"
  echo "adaptrace fuzz: $target for $seconds s (log: $log)" >&2
  status=0
  # shellcheck disable=SC2086,SC2046  # FUZZ_FLAGS and target_flags are lists of flags
  ASAN_OPTIONS="$ASAN_OPTIONS$(target_asan_options "$target")" \
    "$build_dir/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=$max_seed_bytes -dict="$(dict_of "$target")" -print_final_stats=1 \
    $(target_flags "$target") -artifact_prefix="$findings/" ${FUZZ_SEED:+-seed=$FUZZ_SEED} \
    ${FUZZ_FLAGS:-} "$corpus" >"$log" 2>&1 </dev/null || status=$?
  runs=$(grep -h 'stat::number_of_executed_units' "$log" | awk '{s += $2} END {print s + 0}')
  corpus_size=$(find "$corpus" -type f | wc -l)
  if [ "$status" -ne 0 ]; then
    failed+=("$target")
    summary+=("$(printf '%-16s %10s executions  corpus %5s  FAILED (exit %s)' "$target" "$runs" "$corpus_size" "$status")")
    echo "adaptrace fuzz: $target FAILED; the report:" >&2
    grep -E -A40 '==[0-9]+==ERROR|==fuzz==|runtime error|ALARM|Timeout|out-of-memory|leak' "$log" | head -80 >&2 || tail -40 "$log" >&2
    ls "$findings" >&2
  else
    summary+=("$(printf '%-16s %10s executions  corpus %5s  ok' "$target" "$runs" "$corpus_size")")
  fi
done

echo "adaptrace fuzz: $seconds s per target, $((SECONDS - fuzz_start)) s of fuzzing in all"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "adaptrace fuzz: findings in ${failed[*]}: inputs in $build_dir/findings/; see docs/fuzzing.md" >&2
  exit 1
fi
