#!/usr/bin/env bash
# Flash and RAM of the dynamic inclinometer on a Cortex-M4F (arm-none-eabi-g++ -Os, hard float),
# measured as in docs/embedded.md: an image with one DynamicInclinometer<float>
# (bench/fusion_firmware_main.cpp) minus the same loop without it; the link map must hold no
# heap and no exception machinery.
#
#   scripts/broad-benchmark-embedded.sh [OUT_DIR]      (default: build/embedded)
#
# Fails when the image exceeds the budget: 14 KB of flash, 1.125 KB of RAM (ctest
# fusion_cortex_m4f_size; exit code 77, skipped, without the toolchain). The budget was 12 KB / 1 KB
# before the vehicle model, the speed aiding and the fault checks (docs/benchmarks.md).
#
# Flash = .isr_vector + .text + .rodata + .ARM.exidx + .init_array + .data, RAM = .data + .bss
# (the stack is separate). The flags are those of cmake/arm-none-eabi-cortex-m4f.cmake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build/embedded}"
mkdir -p "$out"
cxx=arm-none-eabi-g++
command -v "$cxx" >/dev/null || { echo "arm-none-eabi-g++ not installed (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi)"; exit 77; }
cpu="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
cflags="$cpu -Os -ffunction-sections -fdata-sections -fno-math-errno"
cxxflags="$cflags -std=c++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Wconversion -Wdouble-promotion -Werror"
ldflags="--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -nostartfiles -T$root/embedded/cortex-m4f.ld"

arm-none-eabi-gcc $cflags -c "$root/embedded/startup.c" -o "$out/startup.o"
image() {  # image NAME EXTRA_FLAGS...
  local name=$1; shift
  $cxx $cxxflags "$@" -I"$root/include" -c "$root/bench/fusion_firmware_main.cpp" -o "$out/$name.o"
  $cxx $cpu $ldflags "$out/$name.o" "$out/startup.o" -o "$out/$name.elf" -Wl,-Map="$out/$name.map"
}
image fw_fusion_baseline -DCLINO_FUSION_BASELINE
image fw_fusion

sizes() {  # sizes ELF -> "flash ram"
  arm-none-eabi-size -A -d "$1" | awk '
    $1 == ".isr_vector" || $1 == ".text" || $1 == ".rodata" || $1 == ".ARM.exidx" || $1 == ".init_array" { f += $2 }
    $1 == ".data" { f += $2; r += $2 } $1 == ".bss" { r += $2 }
    END { print f, r }'
}
read -r bf br < <(sizes "$out/fw_fusion_baseline.elf")
read -r ff fr < <(sizes "$out/fw_fusion.elf")
sym() { local h; h=$(arm-none-eabi-nm -S "$out/fw_fusion.o" | awk -v s="$1" '$4 == s { print $2 }'); echo $((16#$h)); }

# No heap, no exceptions, no RTTI in the image (symbols and the kept part of the map).
bad=$( { arm-none-eabi-nm -a "$out/fw_fusion.elf"; sed '/Discarded input sections/,/Memory Configuration/d' "$out/fw_fusion.map"; } |
  grep -owE '_?malloc|_?free|calloc|realloc|_malloc_r|_free_r|_sbrk(_r)?|_Znw[jm]|_Zna[jm]|_ZdlPv|_ZdaPv|__cxa_throw|__cxa_allocate_exception|__gxx_personality_v0|_Unwind_Resume|_ZTI[A-Za-z0-9_]+' | sort -u | tr '\n' ' ' || true)

echo "Cortex-M4F, $($cxx --version | head -1)"
echo "dynamic inclinometer (float): flash $((ff - bf)) B, RAM $((fr - br)) B (.data + .bss beyond the baseline)"
echo "sizeof DynamicInclinometer<float> = $(sym clino_sizeof_fusion) B (state $(sym clino_sizeof_fusion_state) B, parameters $(sym clino_sizeof_fusion_params) B)"
echo "largest functions of the image (B):"
arm-none-eabi-nm -S --size-sort -C "$out/fw_fusion.elf" | awk '$3 ~ /^[TtWw]$/' | tail -12 |
  while read -r _ size _ name; do printf '  %6d  %s\n' $((16#$size)) "$name"; done
if [ -n "$bad" ]; then echo "FORBIDDEN in the image: $bad"; exit 1; fi
echo "link map: no heap, exception or RTTI symbols"
flash=$((ff - bf)); ram=$((fr - br))
flash_budget=14336 ram_budget=1152
if [ "$flash" -gt "$flash_budget" ] || [ "$ram" -gt "$ram_budget" ]; then
  echo "over the budget of $flash_budget B flash / $ram_budget B RAM"
  exit 1
fi
