#!/usr/bin/env bash
# architecture.loaded_libraries: the programs that a robot cell starts load none of the shared
# libraries that only the camera (libopencv_videoio: FFmpeg, GStreamer) or image decoding
# (libopencv_imgcodecs: GDAL, GDCM, HEIF) need; spgd loads those on first use (dlopen, see
# drivers/src/CMakeLists.txt). Reads the dynamic loader's own list (ldd) of each program, so a
# new link that drags them back in fails here.
# Usage: check_loaded_libraries.sh PROGRAM...
set -euo pipefail
status=0
for program in "$@"; do
  libs=$(ldd "$program")
  count=$(grep -c '=>' <<<"$libs" || true)
  bad=$(grep -E 'libopencv_(videoio|imgcodecs)|libav(codec|format)|libgdal|libgst' <<<"$libs" ||
    true)
  if [[ -n "$bad" ]]; then
    echo "FAIL: $(basename "$program") loads at start:" >&2
    echo "$bad" >&2
    status=1
  else
    echo "ok: $(basename "$program"): $count shared libraries, no video or image codec library"
  fi
done
exit $status
