#!/usr/bin/env python3
"""Helpers of scripts/embedded-report.sh (standard library only, Python >= 3.11).

    report.py stack ELF OBJDUMP_TXT NM_TXT OUT_JSON
        Static worst-case stack of a firmware image built with nightly `-Z emit-stack-sizes`: per-function
        frame sizes from the `.stack_sizes` section, a call graph from the disassembly (direct `bl`/`b`
        calls and tail calls; an indirect call may reach any function whose address appears in .rodata,
        i.e. every vtable or function-pointer entry, except that an indirect edge closing a cycle is
        dropped and that `timing::batch`, which calls a `&dyn Fn` closure, is not taken to call an entry
        of the step table), the deepest path from `Reset`, plus the deepest exception handler and the 104-byte
        extended (FPU) exception frame it pushes. A cycle of direct calls (recursion) is reported.

    report.py doc --log QEMU_LOG --size SIZE_TXT --nm NM_TXT --budgets BUDGETS_TOML [--stack STACK_JSON]
                  --out MARKDOWN --command CMD --checks CHECKS_TXT
        Parses the probe's output, compares it with the budgets, writes the Markdown report, prints a
        summary, and exits 1 if a budget is exceeded, a measured step has no budget, or the run is
        incomplete.
"""

from __future__ import annotations

import argparse
import datetime
import json
import re
import struct
import subprocess
import sys
import tomllib

# ---------------------------------------------------------------------------------------------- names

STEP_CLOSURE = re.compile(r"adcs_fw_probe::timing::time::<.*adcs_fw_probe::(?:steps|laws)::(\w+<\w+>)::\{closure#0\}>::\{closure#0\}$")
VTABLE_SHIM = re.compile(r"^<adcs_fw_probe::timing::time<.*adcs_fw_probe::(?:steps|laws)::(\w+<\w+>)::\{closure#0\}>::\{closure#0\} "
                         r"as core::ops::function::FnOnce<\(usize,\)>>::call_once::\{shim:vtable#0\}$")


def short(name: str) -> str:
    """Readable name of the harness closures (v0-demangled names carry every generic parameter)."""
    m = STEP_CLOSURE.search(name)
    if m:
        return f"step closure of steps::{m.group(1)} (timing::time)"
    m = VTABLE_SHIM.search(name)
    if m:
        return f"vtable shim of steps::{m.group(1)}"
    if name.startswith("adcs_fw_probe::timing::time::<") and "{closure#1}" in name:
        return "empty closure (timing::time)"
    return name


# ---------------------------------------------------------------------------------------------- stack

EXCEPTION_FRAME_FPU = 104  # 8 core registers + s0-s15 + FPSCR + reserved word, pushed on exception entry


def elf_sections(data: bytes) -> dict[str, tuple[int, int, int]]:
    """Section name -> (file offset, size, address) of a little-endian ELF32 file."""
    if data[:4] != b"\x7fELF" or data[4] != 1:
        raise SystemExit("not an ELF32 file")
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    headers = [struct.unpack_from("<IIIIIIIIII", data, shoff + i * shentsize) for i in range(shnum)]
    strtab_off = headers[shstrndx][4]
    out = {}
    for h in headers:
        name_end = data.index(b"\0", strtab_off + h[0])
        name = data[strtab_off + h[0]:name_end].decode()
        out[name] = (h[4], h[5], h[3])
    return out


def uleb128(buf: bytes, pos: int) -> tuple[int, int]:
    value, shift = 0, 0
    while True:
        byte = buf[pos]
        pos += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, pos


def stack(elf: str, objdump_txt: str, nm_txt: str, out_json: str) -> None:
    data = open(elf, "rb").read()
    sec = elf_sections(data)
    if ".stack_sizes" not in sec:
        raise SystemExit("no .stack_sizes section (build with -Z emit-stack-sizes)")
    off, size, _ = sec[".stack_sizes"]
    raw = data[off:off + size]
    frame: dict[int, int] = {}
    pos = 0
    while pos + 4 <= len(raw):
        addr, = struct.unpack_from("<I", raw, pos)
        frame[addr & ~1], pos = uleb128(raw, pos + 4)

    names: dict[int, str] = {}
    for line in open(nm_txt):
        m = re.match(r"([0-9a-f]+) [0-9a-f]+ [tTwW] (.*)", line.strip())
        if m:
            names.setdefault(int(m.group(1), 16) & ~1, m.group(2))

    # Call graph from the disassembly.
    calls: dict[int, set[int]] = {}
    indirect: set[int] = set()
    func_re = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
    branch_re = re.compile(r"^\s*[0-9a-f]+:\s+(b[a-z.]*)\s+([0-9a-f]+) <([^>+]+)>$")
    ind_re = re.compile(r"^\s*[0-9a-f]+:\s+(blx|bx)(?:\.n|\.w)?\s+(r\d+|ip|sl|fp)\b")
    current = None
    for line in open(objdump_txt):
        line = line.rstrip("\n")
        m = func_re.match(line)
        if m:
            current = int(m.group(1), 16)
            calls.setdefault(current, set())
            continue
        if current is None:
            continue
        m = branch_re.match(line)
        if m:
            target = int(m.group(2), 16)
            if target != current:
                calls[current].add(target)
            continue
        if ind_re.match(line):
            indirect.add(current)

    # Address-taken functions: words in .rodata equal to a function entry with the Thumb bit.
    entries = set(calls)
    taken: set[int] = set()
    if ".rodata" in sec:
        roff, rsize, _ = sec[".rodata"]
        for i in range(roff, roff + rsize - 3, 4):
            w, = struct.unpack_from("<I", data, i)
            if w & 1 and (w & ~1) in entries:
                taken.add(w & ~1)
    indirect_calls = {f: taken - calls.get(f, set()) for f in indirect}
    # Refinement for this harness: `timing::batch` calls a `&dyn Fn(usize)` (a timed closure's vtable
    # entry), never an entry of the step table (`fn() -> Stats` in `steps`/`laws`, called by `main`).
    step_fn = re.compile(r"^adcs_fw_probe::(?:steps|laws)::\w+(?:::<[^>]*>)?$")
    table = {f for f in taken if step_fn.match(names.get(f, ""))}
    for f in indirect:
        if names.get(f, "").startswith("adcs_fw_probe::timing::batch"):
            indirect_calls[f] = indirect_calls[f] - table

    unknown: set[int] = set()
    memo: dict[int, tuple[int, list[int]]] = {}
    path_nodes: list[int] = []  # current DFS path
    path_indirect: list[bool] = []  # path_indirect[i]: edge into path_nodes[i] was indirect
    cycles: list[str] = []
    pruned: set[tuple[int, int]] = set()

    def depth(f: int, via_indirect: bool = False) -> tuple[int, list[int], bool]:
        """Deepest stack below `f` (its frame included), the path, and whether a back edge was dropped
        inside (then the result depends on the current path and is not memoized)."""
        if f in memo:
            return memo[f] + (False,)
        path_nodes.append(f)
        path_indirect.append(via_indirect)
        if f not in frame:
            unknown.add(f)
        best, path, path_dependent = 0, [], False
        edges = [(g, False) for g in calls.get(f, ())] + [(g, True) for g in indirect_calls.get(f, ())]
        for g, is_indirect in edges:
            if g in path_nodes:
                # A cycle made of direct calls only is recursion. One that uses an indirect edge comes
                # from the over-approximation (the step table and the closures' vtables share .rodata)
                # and is dropped; recursion through a function pointer would go unnoticed.
                start = path_nodes.index(g)
                if is_indirect or any(path_indirect[start + 1:]):
                    pruned.add((f, g))
                    path_dependent = True
                else:
                    cycles.append(names.get(g, hex(g)))
                continue
            d, p, dep = depth(g, is_indirect)
            path_dependent |= dep
            if d > best:
                best, path = d, p
        path_nodes.pop()
        path_indirect.pop()
        result = (frame.get(f, 0) + best, [f] + path)
        if not path_dependent:
            memo[f] = result
        return result + (path_dependent,)

    by_name = {v: k for k, v in names.items()}
    reset = by_name.get("Reset")
    if reset is None:
        raise SystemExit("no Reset symbol")
    main_depth, main_path, _ = depth(reset)

    # Exception handlers: vector-table words after the initial SP and Reset.
    handlers = set()
    voff, vsize, _ = sec[".vector_table"]
    for i in range(voff + 8, voff + vsize - 3, 4):
        w, = struct.unpack_from("<I", data, i)
        if w & 1 and (w & ~1) in entries:
            handlers.add(w & ~1)
    handler_best, handler_path = 0, []
    for h in handlers:
        d, p, _ = depth(h)
        if d > handler_best:
            handler_best, handler_path = d, p

    total = main_depth + handler_best + EXCEPTION_FRAME_FPU

    # The steps themselves: deepest stack below each timed closure (what a law costs its caller).
    step_best, step_name, step_path = 0, "", []
    for f, n in names.items():
        if STEP_CLOSURE.search(n) and f in calls:
            d, p, _ = depth(f)
            if d > step_best:
                step_best, step_name, step_path = d, short(n), p
    result = {
        "total_bytes": total,
        "main_bytes": main_depth,
        "main_path": [(names.get(f, hex(f)), frame.get(f)) for f in main_path],
        "handler_bytes": handler_best,
        "handler_path": [(names.get(f, hex(f)), frame.get(f)) for f in handler_path],
        "exception_frame_bytes": EXCEPTION_FRAME_FPU,
        "deepest_step_bytes": step_best,
        "deepest_step": step_name,
        "deepest_step_path": [(names.get(f, hex(f)), frame.get(f)) for f in step_path],
        "indirect_callers": sorted(names.get(f, hex(f)) for f in indirect),
        "indirect_targets": len(taken),
        "unknown_frames": sorted(names.get(f, hex(f)) for f in unknown),
        "cycles": sorted(set(cycles)),
        "pruned_indirect_edges": len(pruned),
    }
    json.dump(result, open(out_json, "w"), indent=1)
    print(f"stack: worst case {total} B = main path {main_depth} + handler {handler_best} "
          f"+ exception frame {EXCEPTION_FRAME_FPU}; cycles: {result['cycles'] or 'none'}; "
          f"functions without a frame size: {len(unknown)}")


# ------------------------------------------------------------------------------------------------ doc

def parse_log(path: str) -> dict:
    res = {"steps": [], "inputs": {}, "calib": None, "base": None, "done": False, "header": None}
    for line in open(path, errors="replace"):
        f = line.split()
        if not f:
            continue
        if f[0] == "PROBE":
            res["header"] = (int(f[2]), int(f[3]))
        elif f[0] == "CALIB":
            res["calib"] = (int(f[1]), int(f[2]))
        elif f[0] == "BASE":
            res["base"] = int(f[1])
        elif f[0] == "STEP":
            name, key, scalar = f[1], f[2], f[3]
            n, lo, med, hi = map(int, f[4:8])
            res["steps"].append(dict(name=name, key=key, scalar=scalar, n=n, min=lo, med=med, max=hi))
        elif f[0] == "INPUT":
            res["inputs"].setdefault((f[1], f[2]), []).append(int(f[4]))
        elif f[0] == "DONE":
            res["done"] = True
    return res


def parse_size(path: str) -> dict[str, int]:
    out = {}
    for line in open(path):
        m = re.match(r"^(\.\S+)\s+(\d+)\s+(\d+)", line)
        if m:
            out[m.group(1)] = int(m.group(2))
    return out


def largest_functions(path: str, n: int) -> list[tuple[int, str]]:
    rows = []
    for line in open(path):
        m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) [tTwW] (.*)$", line.strip())
        if m:
            rows.append((int(m.group(1), 16), short(m.group(2))))
    rows.sort(key=lambda r: -r[0])
    return rows[:n]


def fmt(n: int) -> str:
    return f"{n:,}".replace(",", "\u202f")


def doc(a: argparse.Namespace) -> int:
    log = parse_log(a.log)
    budgets = tomllib.load(open(a.budgets, "rb"))
    steps_b = budgets.get("step", {})
    mem_b = budgets.get("memory", {})
    sizes = parse_size(a.size)
    # The memory budgets bound the flight image (f32 flight application, `--features flight-image`); the
    # two-precision probe image is reported for information.
    fsizes = parse_size(a.size_flight) if a.size_flight else sizes
    stack_res = json.load(open(a.stack)) if a.stack else None
    problems: list[str] = []

    if not log["done"]:
        problems.append("probe run incomplete (no DONE line)")
    if log["calib"]:
        insns, ticks = log["calib"]
        ratio = insns / ticks if ticks else 0.0
        if not 39.5 <= ratio <= 40.5:
            problems.append(f"calibration: {ratio:.2f} instructions per tick, expected 40")
    else:
        problems.append("no calibration line")

    rows = []
    for s in log["steps"]:
        b = steps_b.get(s["key"], {}).get(s["scalar"])
        if s["n"] == 0:
            problems.append(f"{s['name']} {s['scalar']}: no inputs measured")
        if b is None:
            problems.append(f"{s['name']} {s['scalar']}: no budget '{s['key']}'.{s['scalar']} in budgets.toml")
            ok = "no budget"
        elif s["max"] > b:
            note = steps_b[s["key"]].get("note")
            problems.append(f"{s['name']} {s['scalar']}: max {s['max']} > budget {b}"
                            + (f". Note in budgets.toml: {note}" if note else ""))
            ok = "**NO**"
        else:
            ok = "yes"
        rows.append((s, b, ok))

    probe_flash = sum(sizes.get(k, 0) for k in (".vector_table", ".text", ".rodata", ".data"))
    flash = sum(fsizes.get(k, 0) for k in (".vector_table", ".text", ".rodata", ".data"))
    ram = sum(fsizes.get(k, 0) for k in (".data", ".bss", ".uninit"))
    flash_b, ram_b, stack_b = (mem_b.get("flash_bytes"), mem_b.get("static_ram_bytes"),
                               mem_b.get("stack_bytes"))
    if flash_b is not None and flash > flash_b:
        problems.append(f"flash {flash} B > budget {flash_b} B")
    if ram_b is not None and ram > ram_b:
        problems.append(f"static RAM {ram} B > budget {ram_b} B")
    if stack_res is not None:
        if stack_res["cycles"]:
            problems.append(f"stack: recursion through {', '.join(stack_res['cycles'])}")
        if stack_b is not None and stack_res["total_bytes"] > stack_b:
            problems.append(f"stack {stack_res['total_bytes']} B > budget {stack_b} B")

    def yn(v, b):
        return "—" if b is None else ("yes" if v <= b else "**NO**")

    rev = subprocess.run(["git", "-C", a.root, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "-C", a.root, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    calls, per_tick = log["header"] or (0, 0)

    md = []
    md.append("# Embedded budget: adcs-core on a Cortex-M4F\n")
    md.append(f"Generated by `{a.command}` on {now} from commit `{rev}`{' (with local changes)' if dirty else ''}. "
              "Do not edit by hand: rerun the script.\n")
    md.append("Target `thumbv7em-none-eabihf`, release profile of `crates/adcs-fw-probe` (opt-level \"s\", LTO, "
              "one codegen unit, `panic-never` build). Counts are **instructions per call** under "
              "`qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -icount shift=0`: SysTick ticks once per "
              f"{per_tick} instructions, each input is timed over {calls} calls minus an empty loop of the same "
              f"length (error about ±0.1 instruction per call). Start-up calibration: an assembly loop of "
              f"{fmt(log['calib'][0]) if log['calib'] else '?'} instructions measured "
              f"{fmt(log['calib'][1]) if log['calib'] else '?'} ticks. Subtracted empty-call cost: "
              f"{log['base']} instructions. Instructions are not cycles: on silicon expect more "
              "(multi-cycle FPU divides and square roots, flash wait states).\n")
    md.append("A step passes when its **maximum** over the input set is within its budget "
              "(`crates/adcs-fw-probe/budgets.toml`; f32 from DESIGN.md, f64 = 100× f32, reasons there).\n")
    md.append("## Instructions per call\n")
    md.append("| step | scalar | inputs | min | median | max | budget | within? |")
    md.append("|---|---|--:|--:|--:|--:|--:|---|")
    for s, b, ok in rows:
        md.append(f"| `{s['name']}` | {s['scalar']} | {s['n']} | {fmt(s['min'])} | {fmt(s['med'])} | "
                  f"{fmt(s['max'])} | {fmt(b) if b is not None else '—'} | {ok} |")
    md.append("")
    hw = next((s for s in log["steps"] if s["name"] == "scalar.sqrt_hw" and s["scalar"] == "f32"), None)
    sw = next((s for s in log["steps"] if s["name"] == "scalar.libm_sqrtf"), None)
    if hw and sw:
        md.append(f"Square root, f32: the `vsqrt.f32` shim (`Real::sqrt_hw`) costs {hw['med']} instructions, "
                  f"libm 0.2's software `sqrtf` {sw['med']} (median; {sw['min']} for 0).\n")
    md.append("Per-input counts (input-set order, see `crates/adcs-fw-probe/src/inputs.rs`):\n")
    md.append("```text")
    for (name, scalar), counts in log["inputs"].items():
        md.append(f"{name:24} {scalar}  " + " ".join(f"{c:>6}" for c in counts))
    md.append("```\n")

    md.append("## Memory\n")
    md.append("| quantity | bytes | budget | within? |")
    md.append("|---|--:|--:|---|")
    img = "flight image: " if a.size_flight else ""
    md.append(f"| {img}flash (.vector_table + .text + .rodata + .data) | {fmt(flash)} | "
              f"{fmt(flash_b) if flash_b else '—'} | {yn(flash, flash_b)} |")
    md.append(f"| {img}static RAM (.data + .bss + .uninit) | {fmt(ram)} | {fmt(ram_b) if ram_b else '—'} | "
              f"{yn(ram, ram_b)} |")
    if stack_res is not None:
        md.append(f"| {img}worst-case stack (static) | {fmt(stack_res['total_bytes'])} | "
                  f"{fmt(stack_b) if stack_b else '—'} | {yn(stack_res['total_bytes'], stack_b)} |")
    else:
        md.append(f"| worst-case stack (static) | not measured | {fmt(stack_b) if stack_b else '—'} | — |")
    if a.size_flight:
        md.append(f"| probe image (every step, f32 and f64; for information) | {fmt(probe_flash)} | — | — |")
    md.append("")
    secs = (".vector_table", ".text", ".rodata", ".data", ".bss", ".uninit")
    if a.size_flight:
        md.append("The **flight image** (`cargo build --release --features panic-never,flight-image` in "
                  "`crates/adcs-fw-probe`) links what an f32 flight application links: `app::step::<f32>` "
                  "(MEKF, TRIAD, modes, B-dot, safe spin, sun pointing, quaternion feedback, re-planning "
                  "guidance, dipole allocation, IGRF-14 with its coefficient table, Sun, frames), the TLE "
                  "parse, the start-up code and the timing harness; laws the application does not "
                  "dispatch (bang-bang B-dot, momentum management, rod drive, QUEST, CSS, Fourier "
                  "programs) are not in it. Its sections: "
                  + ", ".join(f"`{k}` {fmt(fsizes.get(k, 0))}" for k in secs) + ". ")
    md.append("Probe image sections: " + ", ".join(f"`{k}` {fmt(sizes.get(k, 0))}" for k in secs) + ". ")
    md.append("The probe image holds every step in both f32 and f64 (with the soft-float f64 library) plus "
              "the harness and every input set, so it overstates what a flight image needs.\n")
    if stack_res is not None:
        md.append("Worst-case stack: the deepest call path from `Reset` "
                  f"({fmt(stack_res['main_bytes'])} B), plus the deepest exception handler "
                  f"({fmt(stack_res['handler_bytes'])} B) and its {stack_res['exception_frame_bytes']}-byte "
                  "FPU exception frame. Frame sizes come from nightly `-Z emit-stack-sizes` "
                  "(`-Z build-std=core`, same sources and profile); the call graph from the disassembly, "
                  "with every indirect call assumed to reach any function whose address is stored in "
                  f".rodata ({stack_res['indirect_targets']} such functions; "
                  f"{stack_res['pruned_indirect_edges']} indirect edges that would close a cycle, "
                  "impossible in this harness, are dropped). "
                  f"Functions without a recorded frame (counted as 0): "
                  f"{', '.join('`' + n + '`' for n in stack_res['unknown_frames']) or 'none'}.\n")
        md.append(f"The deepest single step is {stack_res['deepest_step']}: "
                  f"{fmt(stack_res['deepest_step_bytes'])} B below its call. The whole-image path below is an "
                  "upper bound: the analysis lets each step's batch call any step's closure.\n")
        md.append("Deepest path (frame bytes):\n")
        md.append("```text")
        for n, fsz in stack_res["main_path"]:
            md.append(f"{fsz if fsz is not None else '?':>5}  {short(n)}")
        md.append("```\n")
    md.append("Largest functions (`arm-none-eabi-nm -S --size-sort -C`):\n")
    md.append("| bytes | function |")
    md.append("|--:|---|")
    for sz, name in largest_functions(a.nm, 12):
        md.append(f"| {fmt(sz)} | `{name}` |")
    md.append("")

    md.append("## Link checks\n")
    for line in open(a.checks):
        if line.strip():
            md.append(f"- {line.strip()}")
    md.append("")
    if a.profiles:
        md.append("## Supported build profiles\n")
        md.append(
            "Supported build profiles: opt-level \"s\", \"z\", 2 and 3, each with fat LTO or none, with and "
            "without overflow checks; one codegen unit and `panic = \"abort\"` throughout. Each links the "
            "flight image with the operations interfaces (`--features panic-never,ops`: the parameter "
            "table validated at boot, `app::step::<f32>`, the TLE parse, SGP4, a telecommand frame "
            "decoded, the telemetry record encoded, a checkpoint saved and restored) with the panic "
            "handler calling an undefined symbol, so a profile links only if no panic path survives "
            "(cargo profile `pn` of `crates/adcs-fw-probe/Cargo.toml`, settings from `CARGO_PROFILE_PN_*`). "
            "Overflow checks apply to the flight software (adcs-core and the application); libm and "
            "nalgebra are built without them (their fixed-size index arithmetic, not the flight "
            "software's). Flash is .vector_table + .text + .rodata + .data of that image.\n"
        )
        md.extend(line.rstrip("\n") for line in open(a.profiles) if line.strip())
        md.append("")
    unused = sorted(k for k in steps_b if k not in {s["key"] for s in log["steps"]})
    if unused:
        md.append("## Budgets without a probe step yet\n")
        md.append(", ".join(f"`{k}` ({steps_b[k].get('f32')})" for k in unused) + ".\n")
    md.append("## Result\n")
    if problems:
        md.append("Budget check **failed**:\n")
        md.extend(f"- {p}" for p in problems)
    else:
        md.append("Every measured step and the memory totals are within budget.")
    md.append("")
    open(a.out, "w").write("\n".join(md))

    print(f"flash {flash} B (budget {flash_b}), static RAM {ram} B (budget {ram_b})"
          + (f", stack {stack_res['total_bytes']} B (budget {stack_b})" if stack_res else ""))
    for s, b, ok in rows:
        print(f"  {s['name']:24} {s['scalar']}  min {s['min']:>7}  med {s['med']:>7}  max {s['max']:>7}"
              f"  budget {b if b is not None else '-':>7}  {ok.strip('*')}")
    if problems:
        print("BUDGET CHECK FAILED:")
        for p in problems:
            print(f"  - {p.split('. Note in budgets.toml')[0]}")
        return 1
    print("all within budget")
    return 0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("stack")
    s.add_argument("elf")
    s.add_argument("objdump")
    s.add_argument("nm")
    s.add_argument("out")
    d = sub.add_parser("doc")
    for arg in ("--log", "--size", "--nm", "--budgets", "--out", "--command", "--checks", "--root"):
        d.add_argument(arg, required=True)
    d.add_argument("--stack")
    d.add_argument("--size-flight")
    d.add_argument("--profiles", help="markdown table of the panic-never profile matrix")
    a = p.parse_args()
    if a.cmd == "stack":
        stack(a.elf, a.objdump, a.nm, a.out)
        return 0
    return doc(a)


if __name__ == "__main__":
    sys.exit(main())
