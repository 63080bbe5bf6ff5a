/*
 * MuJoCo's fatal errors, recovered where the program can go on.
 *
 * MuJoCo answers an unrecoverable condition (its stack overflowing, an allocation failing) with
 * mju_error, whose user hook must not return. Inside one of the calls below the hook jumps back to
 * the call (longjmp to a setjmp taken by this file on the same thread), which then returns 1 with
 * MuJoCo's message; the caller treats the mjData as spoiled until mj_resetData. Only C frames
 * (this file's and MuJoCo's) lie between the setjmp and the longjmp: no Rust frame is ever
 * skipped. Outside these calls (compiling a model, rendering) the hook hands the message to
 * mjilc_fatal, in Rust, which ends the process as before.
 *
 * MuJoCo's Python bindings recover the same way (their hook throws a C++ exception that
 * unwinds MuJoCo's frames); its step holds no resource a jump would leak, only the mjData stack
 * pointer, which mj_resetData resets.
 */
#include <setjmp.h>
#include <stddef.h>
#include <string.h>

#include <mujoco/mujoco.h>

/* In Rust (src/mujoco/hooks.rs): prints the message and ends the process; never returns. */
extern void mjilc_fatal(const char* msg);

/* The jump target of the guarded call running on this thread, if any. */
static _Thread_local jmp_buf* active = NULL;
static _Thread_local char message[512];

void mjilc_on_error(const char* msg) {
  if (active != NULL) {
    jmp_buf* target = active;
    active = NULL;
    strncpy(message, msg != NULL ? msg : "(no message)", sizeof message - 1);
    message[sizeof message - 1] = '\0';
    longjmp(*target, 1);
  }
  mjilc_fatal(msg);
}

/* Copies the message of the error that ended the last guarded call into out (n bytes). */
static void take_message(char* out, int n) {
  if (out != NULL && n > 0) {
    strncpy(out, message, (size_t)n - 1);
    out[n - 1] = '\0';
  }
}

#define GUARDED(call)                \
  do {                               \
    jmp_buf env;                     \
    jmp_buf* outer = active;         \
    if (setjmp(env) != 0) {          \
      active = outer;                \
      take_message(out, n);          \
      return 1;                      \
    }                                \
    active = &env;                   \
    call;                            \
    active = outer;                  \
    return 0;                        \
  } while (0)

int mjilc_step(const mjModel* m, mjData* d, char* out, int n) { GUARDED(mj_step(m, d)); }

int mjilc_forward(const mjModel* m, mjData* d, char* out, int n) { GUARDED(mj_forward(m, d)); }

int mjilc_inverse(const mjModel* m, mjData* d, char* out, int n) { GUARDED(mj_inverse(m, d)); }

int mjilc_kinematics(const mjModel* m, mjData* d, char* out, int n) {
  GUARDED(mj_kinematics(m, d));
}

int mjilc_make_data(const mjModel* m, mjData** d, char* out, int n) {
  GUARDED(*d = mj_makeData(m));
}

int mjilc_copy_model(const mjModel* m, mjModel** copy, char* out, int n) {
  GUARDED(*copy = mj_copyModel(NULL, m));
}
