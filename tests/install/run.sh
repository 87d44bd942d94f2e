#!/usr/bin/env bash
# The install test of `make test` (ctest install_package and
# library_only_build): csmfrac used the way an outside project uses it.
#   run.sh package BUILD_DIR SOURCE_DIR WORK_DIR
#     cmake --install into WORK_DIR/prefix, then tests/install/consumer
#     built against it with find_package and with pkg-config, and run.
#   run.sh subdirectory BUILD_DIR SOURCE_DIR WORK_DIR
#     the consumer with csmfrac added by add_subdirectory, the renderer and
#     the viewer off: no OpenGL, EGL, GLFW, ImGui or stb is looked for, and
#     the tool it builds has no render or view command.
# CMAKE, CXX and GENERATOR (from ctest: the build's own) default to what
# PATH has and Ninja.
set -euo pipefail
mode=$1 build=$2 source=$3 work=$4
cmake=${CMAKE:-cmake} cxx=${CXX:-c++} generator=${GENERATOR:-Ninja}
consumer="$source/tests/install/consumer"
rm -rf "$work"
mkdir -p "$work"

# The consumer exits 0 only when its bar broke.
run_consumer() {
  local out
  out=$("$1")
  echo "$out"
  [[ $out == "consumer: "*" pieces" ]] || { echo "install test: unexpected consumer output" >&2; exit 1; }
}

case "$mode" in
  package)
    "$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
    for f in lib/libcsmfrac.a include/csmfrac/csmfrac.hpp bin/csmfrac lib/cmake/csmfrac/csmfracConfig.cmake \
             lib/cmake/csmfrac/csmfracConfigVersion.cmake lib/pkgconfig/csmfrac.pc; do
      [[ -f $work/prefix/$f ]] || { echo "install test: $f was not installed" >&2; exit 1; }
    done
    "$work/prefix/bin/csmfrac" --version
    echo "== find_package"
    "$cmake" -S "$consumer" -B "$work/find_package" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/find_package.log" || { cat "$work/find_package.log"; exit 1; }
    "$cmake" --build "$work/find_package" >>"$work/find_package.log" || { cat "$work/find_package.log"; exit 1; }
    run_consumer "$work/find_package/consumer"
    echo "== pkg-config"
    flags=$(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs csmfrac)
    echo "pkg-config --cflags --libs csmfrac: $flags"
    # shellcheck disable=SC2086
    "$cxx" -O2 "$consumer/main.cpp" -o "$work/pkg_config_consumer" $flags
    run_consumer "$work/pkg_config_consumer"
    ;;
  subdirectory)
    "$cmake" -S "$consumer" -B "$work/sub" -G "$generator" -DCMAKE_BUILD_TYPE=Release -DCSMFRAC_SOURCE="$source" \
      >"$work/sub.log" || { cat "$work/sub.log"; exit 1; }
    if grep -E -i '^(glfw3_DIR|OPENGL_|STB_|IMGUI_)[A-Za-z_]*:[A-Z]+=.*[^-]$' "$work/sub/CMakeCache.txt" \
         | grep -v -i 'NOTFOUND' ; then
      echo "install test: the library-only build looked for rendering or viewer packages (above)" >&2
      exit 1
    fi
    "$cmake" --build "$work/sub" -j "${JOBS:-2}" >>"$work/sub.log" || { tail -30 "$work/sub.log"; exit 1; }
    run_consumer "$work/sub/consumer"
    tool="$work/sub/csmfrac/csmfrac"
    if "$tool" render x.json 2>"$work/render.err"; then echo "install test: render ran" >&2; exit 1; fi
    grep -q "unknown command 'render'" "$work/render.err" || { cat "$work/render.err" >&2; exit 1; }
    "$tool" run "$source/scenes/single_tet.json" --frames 5 --quiet --out "$work/run"
    [[ -f $work/run/summary.json ]] || { echo "install test: the tool wrote no summary" >&2; exit 1; }
    ;;
  *) echo "run.sh: unknown mode $mode" >&2; exit 2 ;;
esac
echo "install test ($mode): ok"
