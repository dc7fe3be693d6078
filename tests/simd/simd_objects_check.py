#!/usr/bin/python3
"""The per-target objects keep their vector instructions to themselves (engine/simd_target.hpp).

  simd_objects_check.py OBJDUMP OBJECT...

For each object of the avx2 or avx512 copy (its directory names the target): every function
outside the target's namespace (std's, the shared engine headers', anything the linker may take
from this object for the whole program) has no VEX or EVEX instruction (ymm, zmm, mask registers,
or AVX on xmm), and the
target's own functions do have some (the pragma took effect). No object has a fused
multiply-add (the scalar loop's bits need -ffp-contract=off). Exit 1 naming each offender."""
import re
import subprocess
import sys

# ymm, zmm and mask registers, or any VEX/EVEX-encoded instruction (vmovsd on an xmm register
# is AVX too): the mnemonic, after the address column, starting with v.
WIDE = re.compile(r"%ymm|%zmm|%k[1-7]|:\s+v[a-z0-9]+\s")
FMA = re.compile(r"\bvf(n?)m(add|sub)")


def functions(objdump, path):
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", "-C", path], check=True,
                         capture_output=True, text=True).stdout
    name, body = None, []
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            if name:
                yield name, body
            name, body = m.group(1), []
        elif name and line.startswith(" "):
            body.append(line)
    if name:
        yield name, body


def main():
    # ctest passes each copy's objects as one ;-separated argument ($<TARGET_OBJECTS:...>).
    objdump = sys.argv[1]
    objects = [o for arg in sys.argv[2:] for o in arg.split(";") if o]
    problems, wide_own = [], 0
    for path in objects:
        target = "avx512" if "kernels_avx512" in path else "avx2" if "kernels_avx2" in path else "scalar"
        for name, body in functions(objdump, path):
            text = "\n".join(body)
            if FMA.search(text):
                problems.append(f"{path}: {name}: a fused multiply-add")
            own = f"granlab::{target}::" in name
            if target == "scalar":
                continue
            if WIDE.search(text):
                if own:
                    wide_own += 1
                else:
                    problems.append(f"{path}: {name}: {target} instructions outside granlab::{target}")
    if any("kernels_avx" in p for p in objects) and wide_own == 0:
        problems.append("no function of a vector copy uses its vector registers: the pragma did not take")
    for p in problems[:40]:
        print(p)
    print(f"{len(objects)} objects, {wide_own} target functions with vector code, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
