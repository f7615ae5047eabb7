/* QEMU mps2-an386 (MPS2 with the AN386 Cortex-M4 FPGA image): ZBT SSRAM1 (4 MiB) is mapped at
 * 0x0000_0000 and holds code and the vector table; SSRAM2/3 (4 MiB) at 0x2000_0000 is data RAM
 * (`info mtree` in the QEMU 7.2 monitor).
 *
 * The timing image (every step in f32 and f64, every input set) is not a flight image and needs more
 * than an on-board computer has, so it may use 1 MiB of SSRAM1. What must fit the on-board computer is
 * the flight image (`--features flight-image`): scripts/embedded-report.sh checks its flash, static RAM
 * and stack against budgets.toml [memory] (DESIGN: 64 KiB flash, 8 KiB RAM, 4 KiB stack), and RAM
 * stays at the 64 KiB such a computer has. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
