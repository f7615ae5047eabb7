/* QEMU mps2-an386 (MPS2 with the AN386 Cortex-M4 FPGA image): ZBT SSRAM1 (4 MiB) is mapped at
 * 0x0000_0000 and holds code and the vector table; SSRAM2/3 (4 MiB) at 0x2000_0000 is data RAM
 * (`info mtree` in the QEMU 7.2 monitor). The probe claims only what the target on-board computer has:
 * 256 KiB of flash and 64 KiB of RAM, so a build that would not fit there does not link here either. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
