/* Compiler portability for the core: no chip header, only what a compiler needs to know.
 * SDCC's pic16 port makes every unqualified pointer a 3-byte generic pointer and dereferences it
 * through a library call (tens of cycles per access); the core's state is always in RAM, so on
 * SDCC its pointers are declared to data space. Host compilers see nothing. */
#ifndef ARMKIT_FW_COMPILER_H
#define ARMKIT_FW_COMPILER_H

#if defined(__SDCC_pic16)
#define FW_DATA __data
#else
#define FW_DATA
#endif

#endif
