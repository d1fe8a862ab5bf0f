/* Arm MPS2 AN505 (Cortex-M33) as QEMU models it, run in the Secure state it
   boots in: code in SSRAM1's Secure alias at 0x10000000 (the initial Secure
   VTOR), data in SSRAM2's Secure alias at 0x38000000. */
MEMORY
{
  FLASH : ORIGIN = 0x10000000, LENGTH = 4M
  RAM   : ORIGIN = 0x38000000, LENGTH = 2M
}
