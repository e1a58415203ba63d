// The column kernel for one instruction set (flags in src/CMakeLists.txt).
#define FRDP_COLUMN_KERNEL_NAME ColumnKernelGeneric
#include "solve/column_kernel.inc"
