/* embedded/workload.c - see workload.h.  Outputs live in static buffers:
 * a firmware would keep them in its own state; the library allocates
 * nothing. */
#include <string.h>
#include "workload.h"
#include "mvg/recon.h"

int emb_small_ram;

__attribute__((weak, noinline)) void emb_stage(const char *name)
{
    __asm__ volatile("" : : "r"(name) : "memory"); /* keep the call */
}

const char emb_workload_name[] = "mvg_reconstruct_uncalibrated";
#include "workload_pipeline.inc"
