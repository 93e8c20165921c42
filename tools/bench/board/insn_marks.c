/* A qemu-user TCG plugin (API v1, Debian 12's qemu 7.2) for `hpe bench board`: counts the guest
 * instructions a program executes and, at every *mark*, writes the count so far to a file. A mark is
 * the harmless system call write(-1, NULL, HPE_MARK_MAGIC | code), which the guest makes through
 * tools/common/insn_mark.h (it fails with EBADF and does nothing else); code is 0..255. The counts
 * are exact and do not move from run to run, which is what makes them a board-cost measure (time
 * under qemu means nothing).
 *
 *   qemu-aarch64 -plugin lib/hpe-insn-marks.so,out=marks.txt -L /usr/aarch64-linux-gnu PROG ARGS
 *
 * marks.txt: one line per mark, "CODE COUNT" (COUNT: guest instructions from the start up to and
 * including the mark's system call), then "end COUNT" at exit.
 *
 * With functions=FILE as a second argument it also attributes the engine's instructions to the
 * guest's functions: every translation block counts its executions, and between the first and the
 * sixth clock mark of each frame (Pipeline::Process, tools/common/insn_mark.h) those executions
 * times the block's instructions are added to the block. FILE: one line per block that ran in the
 * engine, "COUNT SYMBOL" (qemu's symbol of its first instruction, mangled; "?" without one). The
 * lines add up to exactly the engine's count from the marks.
 *
 * Only the few declarations of the plugin API this file uses are written here: the header,
 * qemu-plugin.h, is not in a Debian 12 package. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXPORT __attribute__((visibility("default")))
#define HPE_MARK_MAGIC 0x48504d00u /* "HPM\0"; the low byte is the mark's code */

typedef uint64_t qemu_plugin_id_t;
typedef struct {
  const char *target_name;
  struct {
    int min, cur;
  } version;
  bool system_emulation;
  union {
    struct {
      int smp_vcpus, max_vcpus;
    } system;
  };
} qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*tb_trans_cb)(qemu_plugin_id_t, struct qemu_plugin_tb *);
typedef void (*udata_cb)(qemu_plugin_id_t, void *);
typedef void (*syscall_cb)(qemu_plugin_id_t, unsigned int, int64_t, uint64_t, uint64_t, uint64_t, uint64_t, uint64_t,
                           uint64_t, uint64_t, uint64_t);
struct qemu_plugin_insn;
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, tb_trans_cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *, size_t);
const char *qemu_plugin_insn_symbol(const struct qemu_plugin_insn *);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb *, enum qemu_plugin_op, void *, uint64_t);
void qemu_plugin_register_vcpu_syscall_cb(qemu_plugin_id_t, syscall_cb);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, udata_cb, void *);

EXPORT int qemu_plugin_version = 1;

static uint64_t g_count;     /* guest instructions so far (one vCPU: the programs measured are single-threaded) */
static int64_t g_write_nr;   /* the guest's number for write(2) */
static FILE *g_out;

/* functions=FILE: a slot per translated block, in chunks that never move (the inline counters
 * point into them). */
typedef struct {
  const char *symbol;
  uint64_t insns;   /* the block's instructions */
  uint64_t execs;   /* executions so far */
  uint64_t start;   /* execs at the engine's start in this frame */
  uint64_t engine;  /* executions inside the engine */
} Block;
enum { kChunk = 65536, kMaxChunks = 1024 };
static Block *g_chunks[kMaxChunks];
static size_t g_blocks;
static FILE *g_functions;
static int g_clock; /* clock marks since the frame's mark */

static Block *BlockAt(size_t i) { return &g_chunks[i / kChunk][i % kChunk]; }

static void OnTranslate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
  (void)id;
  /* A system call ends its translation block, so at a mark the block's whole count is already added. */
  const size_t n = qemu_plugin_tb_n_insns(tb);
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, n);
  if (g_functions == NULL || n == 0) return;
  if (g_blocks % kChunk == 0) {
    if (g_blocks / kChunk >= kMaxChunks) return; /* more blocks than any hpe run translates */
    g_chunks[g_blocks / kChunk] = calloc(kChunk, sizeof(Block));
    if (g_chunks[g_blocks / kChunk] == NULL) return;
  }
  Block *b = BlockAt(g_blocks++);
  b->symbol = qemu_plugin_insn_symbol(qemu_plugin_tb_get_insn(tb, 0));
  b->insns = n;
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &b->execs, 1);
}

/* The engine runs from a frame's first clock mark to its sixth. */
static void OnClock(unsigned code) {
  if (code == 1) {
    g_clock = 0;
    return;
  }
  if (code != 2) return;
  if (g_clock == 0)
    for (size_t i = 0; i < g_blocks; ++i) BlockAt(i)->start = BlockAt(i)->execs;
  if (g_clock == 5)
    for (size_t i = 0; i < g_blocks; ++i) BlockAt(i)->engine += BlockAt(i)->execs - BlockAt(i)->start;
  ++g_clock;
}

static void OnSyscall(qemu_plugin_id_t id, unsigned int vcpu, int64_t num, uint64_t a1, uint64_t a2, uint64_t a3,
                      uint64_t a4, uint64_t a5, uint64_t a6, uint64_t a7, uint64_t a8) {
  (void)id; (void)vcpu; (void)a4; (void)a5; (void)a6; (void)a7; (void)a8;
  /* 32-bit guests' registers may arrive zero- or sign-extended: compare the low 32 bits. */
  if (num != g_write_nr || (uint32_t)a1 != 0xffffffffu || a2 != 0 || ((uint32_t)a3 & 0xffffff00u) != HPE_MARK_MAGIC)
    return;
  fprintf(g_out, "%u %" PRIu64 "\n", (unsigned)(a3 & 0xffu), g_count);
  if (g_functions != NULL) OnClock((unsigned)(a3 & 0xffu));
}

static void OnExit(qemu_plugin_id_t id, void *p) {
  (void)id; (void)p;
  fprintf(g_out, "end %" PRIu64 "\n", g_count);
  fclose(g_out);
  if (g_functions != NULL) {
    for (size_t i = 0; i < g_blocks; ++i) {
      const Block *b = BlockAt(i);
      if (b->engine != 0) fprintf(g_functions, "%" PRIu64 " %s\n", b->engine * b->insns, b->symbol ? b->symbol : "?");
    }
    fclose(g_functions);
  }
}

EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv) {
  const char *out = NULL, *functions = NULL;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "out=", 4) == 0) out = argv[i] + 4;
    if (strncmp(argv[i], "functions=", 10) == 0) functions = argv[i] + 10;
  }
  if (out == NULL) {
    fprintf(stderr, "hpe-insn-marks: give the output file: -plugin hpe-insn-marks.so,out=FILE\n");
    return -1;
  }
  if (strcmp(info->target_name, "aarch64") == 0) {
    g_write_nr = 64;
  } else if (strcmp(info->target_name, "arm") == 0) {
    g_write_nr = 4; /* EABI */
  } else if (strcmp(info->target_name, "x86_64") == 0) {
    g_write_nr = 1;
  } else {
    fprintf(stderr, "hpe-insn-marks: no write(2) number known for target %s\n", info->target_name);
    return -1;
  }
  g_out = fopen(out, "w");
  if (g_out == NULL) {
    fprintf(stderr, "hpe-insn-marks: cannot write %s\n", out);
    return -1;
  }
  if (functions != NULL) {
    g_functions = fopen(functions, "w");
    if (g_functions == NULL) {
      fprintf(stderr, "hpe-insn-marks: cannot write %s\n", functions);
      return -1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, OnTranslate);
  qemu_plugin_register_vcpu_syscall_cb(id, OnSyscall);
  qemu_plugin_register_atexit_cb(id, OnExit, NULL);
  return 0;
}
