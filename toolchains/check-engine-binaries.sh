#!/usr/bin/env bash
# Enforces DESIGN.md section 3 on engine/: no floating point, no heap, no
# exceptions or RTTI, no OS or libc calls beyond mem*/integer helpers.
#
#   check-engine-binaries.sh ENGINE_SRC_DIR LIB.a [LIB.a ...]
#
# Environment: HPE_NM, HPE_OBJDUMP (the target's binutils), HPE_ARCH
# (x86_64 | aarch64 | armhf), HPE_SANITIZE (1 allows the sanitizer runtime).
#
# Three independent checks, each of which fails the build on its own:
#  1. sources: float/double (and __float128, _Complex) types and literals,
#     floating-point builtins (__builtin_sqrt and kin), inline assembly,
#     new/delete/malloc, throw/try, typeid/dynamic_cast, OS/libc/STL-allocating
#     headers, includes of hal/ or tools/ (comments and string literals are
#     stripped first);
#  2. symbols: every undefined symbol of the engine libraries must be defined
#     by another engine library or be on a short allowlist (mem*, the ARM EABI
#     integer-division and memory helpers, the stack protector);
#  3. instructions: the disassembly must contain no floating-point
#     arithmetic, comparison or conversion instruction of the target
#     (x87/SSE/AVX float ops, ARM VFP/NEON .f32/.f64 ops and vcvt, AArch64
#     scalar and vector float ops). Register moves are not checked: compilers
#     use float registers for integer data too.
set -u
nm_tool=${HPE_NM:-nm}
objdump_tool=${HPE_OBJDUMP:-objdump}
arch=${HPE_ARCH:-x86_64}
sanitize=${HPE_SANITIZE:-0}
# HPE_RULES_SCOPE (a regex of mangled function names) with HPE_RULES_SCOPE_LIBS
# (a regex of library file names): in those libraries only the matching
# functions are checked, symbols by their relocations (for a library built
# with -fkeep-inline-functions, which also emits the standard library's
# inline functions that the engine never calls).
scope=${HPE_RULES_SCOPE:-}
scope_libs=${HPE_RULES_SCOPE_LIBS:-^$}

if [ $# -lt 2 ]; then
  echo "usage: $0 ENGINE_SRC_DIR LIB.a [LIB.a ...]" >&2
  exit 2
fi
src_dir=$1
shift
failed=0
fail() { echo "engine rules: $*" >&2; failed=1; }

# ---- 1. sources -------------------------------------------------------------
while IFS= read -r -d '' f; do
  out=$(perl -0777 -ne '
    my $s = $_;
    # strip comments and string/char literals, keeping line count
    $s =~ s{//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|'"'"'(?:\\.|[^'"'"'\\\n])+'"'"'}{ my $m=$&; my $n = ($m =~ tr/\n//); ($m =~ m{^"} ? q{""} : " ") . ("\n" x $n) }gse;
    my @l = split /\n/, $s, -1;
    my @raw = split /\n/, $_, -1;  # include paths are string literals: checked before stripping
    for my $i (0..$#l) {
      my $t = $l[$i];
      my $r = $raw[$i] // "";
      my @bad;
      push @bad, "floating-point type" if $t =~ /\b(float|double|_Float\d+|__fp16|__bf16)\b/;
      push @bad, "floating-point literal" if $t =~ /(?<![\w.])(\d[\d'"'"']*\.\d*|\.\d+)([eE][+-]?\d+)?[fFlL]?(?![\w.])/ || $t =~ /(?<![\w.])\d+[eE][+-]?\d+[fFlL]?\b/ || $t =~ /\b0[xX][\da-fA-F]*\.?[\da-fA-F]*[pP][+-]?\d+/;
      push @bad, "heap allocation" if $t =~ /\bnew\b|\b(malloc|calloc|realloc|aligned_alloc|posix_memalign|strdup|free)\s*\(/ || ($t =~ /\bdelete\b/ && $t !~ /=\s*delete\b/);
      push @bad, "exception" if $t =~ /\b(throw|try|catch)\b/;
      push @bad, "RTTI" if $t =~ /\b(typeid|dynamic_cast)\b/;
      push @bad, "inline assembly" if $t =~ /\b(asm|__asm__|__asm)\b/;
      push @bad, "floating-point builtin" if $t =~ /\b__builtin_(sqrt|cbrt|hypot|exp|exp2|expm1|log|log2|log10|log1p|pow|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|fabs|floor|ceil|round|lround|llround|trunc|rint|lrint|nearbyint|fmod|remainder|fma|fmin|fmax|copysign|frexp|ldexp|modf|huge_val|inf|nan|nans|isnan|isinf|isfinite|isnormal|signbit)[fl]?\b/;
      push @bad, "floating-point type" if $t =~ /\b(__float128|__float80|__ibm128|_Complex|__complex__)\b/;
      push @bad, "forbidden header" if $t =~ /#\s*include\s*<(iostream|istream|ostream|fstream|sstream|cstdio|stdio\.h|cstdlib|stdlib\.h|cmath|math\.h|complex|random|thread|mutex|condition_variable|future|atomic|chrono|ctime|time\.h|string|vector|list|deque|map|set|unordered_map|unordered_set|memory|memory_resource|functional|regex|filesystem|exception|stdexcept|typeinfo|any|valarray|unistd\.h|fcntl\.h|pthread\.h|sys\/[\w.]+|new)>/;
      push @bad, "engine/ must not include hal/ or tools/" if $t =~ /#\s*include/ && $r =~ /#\s*include\s*"(hal|tools)\//;
      printf "%d: %s: %s\n", $i + 1, join(", ", @bad), $l[$i] =~ s/^\s+//r if @bad;
    }' "$f")
  if [ -n "$out" ]; then
    while IFS= read -r line; do fail "${f#"$src_dir"/}:$line"; done <<<"$out"
  fi
done < <(find "$src_dir" -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.cc' -o -name '*.inc' \) -print0)

# ---- 2. symbols -------------------------------------------------------------
defined=$(mktemp)
undefined=$(mktemp)
trap 'rm -f "$defined" "$undefined"' EXIT
for lib in "$@"; do
  if [ ! -f "$lib" ]; then fail "missing library $lib"; continue; fi
  "$nm_tool" --defined-only --format=posix "$lib" 2>/dev/null | awk 'NF >= 2 && $2 != "" {print $1}' >>"$defined"
  if [ -n "$scope" ] && [[ "$(basename "$lib")" =~ $scope_libs ]]; then
    # Only what the scoped functions' code refers to (their relocations).
    "$objdump_tool" -dr "$lib" 2>/dev/null | awk -v scope="$scope" '
      /^[0-9a-f]+ <.*>:$/ { fn = $2; inside = (fn ~ scope); next }
      inside && /^[ \t]+[0-9a-f]+: R_[A-Z0-9_]+[ \t]/ {
        sym = $NF; sub(/[-+]0x[0-9a-f]+$/, "", sym)
        if (sym !~ /^\./) print sym
      }' >>"$undefined"
  else
    "$nm_tool" --undefined-only --format=posix "$lib" 2>/dev/null | awk 'NF >= 2 && $NF != ":" && $2 ~ /^[Uw]$/ {print $1}' >>"$undefined"
  fi
done
sort -u -o "$defined" "$defined"
allow='^(memcpy|memmove|memset|memcmp|__stack_chk_fail|__stack_chk_guard|_GLOBAL_OFFSET_TABLE_|__aeabi_(memcpy[48]?|memmove[48]?|memset[48]?|memclr[48]?|u?idiv|u?idivmod|u?ldivmod|llsl|llsr|lasr|lmul|u?lcmp)|__(u?div|u?mod|popcount|clz|ctz)[sd]i[23]|__(u?div|u?mod)di3)$'
if [ "$sanitize" = 1 ]; then
  allow="${allow}|^__(asan|ubsan|sanitizer|lsan)_|^__(asan|ubsan)[A-Za-z0-9_]*$"
fi
bad_syms=$(sort -u "$undefined" | comm -23 - "$defined" | grep -Ev "$allow" || true)
if [ -n "$bad_syms" ]; then
  while IFS= read -r s; do
    demangled=$(echo "$s" | c++filt 2>/dev/null || echo "$s")
    where=$(for lib in "$@"; do "$nm_tool" -A --undefined-only "$lib" 2>/dev/null | grep -F " $s" | sed 's/:.*//;s/.*\///' ; done | sort -u | tr '\n' ' ')
    fail "forbidden external symbol '$demangled' (float/heap/exception/OS/libc), referenced from: $where"
  done <<<"$bad_syms"
fi

# ---- 3. instructions --------------------------------------------------------
case "$arch" in
  x86_64)
    # float arithmetic/conversion/compare on SSE/AVX, FMA, and x87. Data moves
    # (movaps, xorps, shufps...) also appear in integer code and are not listed.
    pat='^(v?(add|sub|mul|div|sqrt|rsqrt|rcp|min|max|round|hadd|hsub|addsub|dp)(ss|sd|ps|pd|sh|ph)|v?cvt[a-z0-9]*|v?u?comis[sdh]|v?cmp[a-z]*(ss|sd|ps|pd)|vf(n)?m(add|sub)[a-z0-9]*|f(ld|ldz|ld1|st|stp|ild|ist|istp|add|addp|sub|subp|subr|mul|mulp|div|divp|divr|sqrt|xch|ucom|ucomi|comi|com|chs|abs|rndint|scale|prem|sin|cos|ptan|patan|yl2x|2xm1|init|ninit)[a-z]*)$' ;;
  aarch64)
    pat='^(fadd|fsub|fmul|fmulx|fdiv|fsqrt|fmadd|fmsub|fnmadd|fnmsub|fnmul|fneg|fabs|fcvt[a-z]*|scvtf|ucvtf|fcmp|fcmpe|fccmp|fccmpe|fcsel|frint[a-z]*|fmax[a-z]*|fmin[a-z]*|fmla|fmls|faddp|frecp[a-z]*|frsqrt[a-z]*|fcm(eq|ge|gt|le|lt)|fac(ge|gt)|fabd|fjcvtzs)$' ;;
  armhf)
    pat='^(v[a-z]+\.f(16|32|64)|vcvt[a-z]*(\.[a-z0-9]+)*|vsqrt.*|vdiv.*|vmrs|vmsr|vnm?(la|ls|mul).*\.f.*)$' ;;
  *)
    pat='' ; echo "engine rules: no instruction check for arch '$arch'" >&2 ;;
esac
if [ -n "$pat" ]; then
  for lib in "$@"; do
    [ -f "$lib" ] || continue
    hits=$("$objdump_tool" -d --no-show-raw-insn "$lib" 2>/dev/null | awk -v pat="$pat" -v arm="$arch" \
        -v scope="$scope" -v scope_libs="$scope_libs" -v base="$(basename "$lib")" '
      /^[0-9a-f]+ <.*>:$/ { fn = $2 }
      /^In archive|^$/ { next }
      /file format/ { obj = $1; sub(/:$/, "", obj); next }
      /^ *[0-9a-f]+:\t/ {
        line = $0; sub(/^ *[0-9a-f]+:\t/, "", line)
        n = split(line, w, /[ \t]+/)
        i = 1
        while (i <= n && w[i] ~ /^(rep|repz|repe|repnz|repne|lock|notrack|bnd|data16|addr32|cs|ds|es|ss|fs|gs|\{.*\})$/) i++
        m = w[i]
        ops = substr(line, index(line, m) + length(m))
        bad = (m ~ pat) && (scope == "" || base !~ scope_libs || fn ~ scope)
        # (s-registers alone prove nothing: GCC parks integers in them under
        # register pressure and stores NEON integer lanes through them.)
        if (bad) printf "%s %s: %s\n", obj, fn, line
      }' | head -n 20)
    if [ -n "$hits" ]; then
      while IFS= read -r h; do fail "floating-point instruction in $(basename "$lib"): $h"; done <<<"$hits"
    fi
  done
fi

if [ "$failed" -ne 0 ]; then
  echo "engine rules: FAILED (engine/ must be integer-only, heap-free, exception-free and OS-free; DESIGN.md section 3)" >&2
  exit 1
fi
echo "engine rules: ok ($# libraries, arch $arch: no float, heap, exceptions or OS calls)"
