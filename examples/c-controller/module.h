/* What a module's firmware does each turn, in C: sense the 5x5 window,
 * build MODEL.md's key, ask the generated lrc_decide (rules.c, from
 * `lrc emit TABLE.lr --c -o rules.c`) and hand a move to the motors. The
 * C twin of examples/controller's Module::turn. */
#ifndef MODULE_H
#define MODULE_H

#include <stdint.h>

#include "rules.h"

/* A sensed cell: MODEL.md's two bits (bit 0 a module, bit 1 an obstacle). */
enum module_cell { CELL_EMPTY = 0, CELL_MODULE = 1, CELL_OBSTACLE = 2 };

/* What a turn came to. */
enum module_turn {
    TURN_STAYED,       /* the table says STAY */
    TURN_MOVED,        /* the motors made the move */
    TURN_BLOCKED,      /* the motors refused it: the world does not allow it */
    TURN_SENSOR_FAULT  /* a sensor gave no cell, or the centre is not the module */
};

/* The module's hardware, as two calls and their context. */
struct module_io {
    /* The cell at (dx, dy) from the module: dx east, dy north, each in
     * -2..2; anything but an enum module_cell is a fault. */
    int (*sense)(void *ctx, int dx, int dy);
    /* Actuate the move `label` (never LRC_STAY); 0 when it cannot be made. */
    int (*act)(void *ctx, lrc_label label);
    void *ctx;
};

/* The window key of what the module senses; 0 (no valid key has it) on a
 * sensor fault. */
uint64_t module_window(const struct module_io *io);

/* One turn: sense, decide, act. The decision goes to *decided. */
enum module_turn module_step(const struct module_io *io, lrc_label *decided);

#endif
