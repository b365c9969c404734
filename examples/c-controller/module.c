/* The step function of a module's firmware (module.h). */
#include "module.h"

uint64_t module_window(const struct module_io *io)
{
    uint64_t key = 0;
    int c;
    int r;
    /* Column c = 0..4 west to east, row r = 0..4 north to south: cell
     * k = 5c + r owns bits 2k and 2k + 1 (MODEL.md, "The 5x5 view"). */
    for (c = 0; c < 5; c++) {
        for (r = 0; r < 5; r++) {
            int cell = io->sense(io->ctx, c - 2, 2 - r);
            unsigned k = (unsigned)(5 * c + r);
            if (cell != CELL_EMPTY && cell != CELL_MODULE && cell != CELL_OBSTACLE) {
                return 0;
            }
            key |= (uint64_t)cell << (2u * k);
        }
    }
    if ((key >> 24 & 3u) != CELL_MODULE) {
        return 0; /* the centre is the module itself */
    }
    return key;
}

enum module_turn module_step(const struct module_io *io, lrc_label *decided)
{
    uint64_t key = module_window(io);
    lrc_label label;
    *decided = LRC_STAY;
    if (key == 0) {
        return TURN_SENSOR_FAULT;
    }
    label = lrc_decide(key);
    *decided = label;
    if (label == LRC_STAY) {
        return TURN_STAYED;
    }
    return io->act(io->ctx, label) ? TURN_MOVED : TURN_BLOCKED;
}
