/* A host for the step function: one MODEL.md episode of a ROWS x COLS
 * robot on a floor (south-west corner at (0, 0)) under the sequential
 * scheduler, every module running module_step on its own window. The
 * world plays the motors: it makes a decided move when MODEL.md's local
 * rules allow it (else the move is blocked) and ends the episode when the
 * move would disconnect the robot. Prints the trace's move lines and its
 * outcome (moves, rounds) in MODEL.md's JSON Lines, so that it can be
 * compared with `lrc sim TABLE.lr --rect ROWSxCOLS --trace FILE`.
 *
 * Usage: c-controller [ROWS COLS]   (default 3 3, each 1..8) */
#include <stdio.h>
#include <stdlib.h>

#include "module.h"

#define MAX_MODULES 64
#define WIDTH 128
#define HEIGHT 64
#define X0 32 /* grid column of x = 0 */
#define GOAL 5

/* The world: module ids by cell (id + 1, 0 empty), positions by id. */
struct world {
    unsigned char grid[HEIGHT][WIDTH];
    int x[MAX_MODULES];
    int y[MAX_MODULES];
    int n;
    int mover;        /* whose turn it is */
    int disconnects;  /* set when the decided move would disconnect */
    unsigned long moves;
};

static const int DX[9] = {0, 0, 1, 1, 1, 0, -1, -1, -1};
static const int DY[9] = {0, 1, 1, 0, -1, -1, -1, 0, 1};
static const char *const NAME[9] = {"STAY", "N", "NE", "E", "SE", "S", "SW", "W", "NW"};

static int inside(int x, int y)
{
    return x + X0 >= 0 && x + X0 < WIDTH && y >= 0 && y < HEIGHT;
}

/* MODEL.md's cell at (x, y): under the floor an obstacle. */
static int cell_at(const struct world *w, int x, int y)
{
    if (y < 0) {
        return CELL_OBSTACLE;
    }
    if (!inside(x, y)) {
        return CELL_EMPTY;
    }
    return w->grid[y][x + X0] ? CELL_MODULE : CELL_EMPTY;
}

static int sense(void *ctx, int dx, int dy)
{
    const struct world *w = ctx;
    return cell_at(w, w->x[w->mover] + dx, w->y[w->mover] + dy);
}

/* MODEL.md's local rules for the move d from (x, y). */
static int locally_legal(const struct world *w, int x, int y, int d)
{
    int dx = DX[d];
    int dy = DY[d];
    int s;
    if (cell_at(w, x + dx, y + dy) != CELL_EMPTY) {
        return 0;
    }
    if (dx == 0 || dy == 0) {
        /* A slide along modules on one side: (dy, dx) or its opposite. */
        for (s = -1; s <= 1; s += 2) {
            int ex = s * dy;
            int ey = s * dx;
            if (cell_at(w, x + ex, y + ey) == CELL_MODULE
                && cell_at(w, x + dx + ex, y + dy + ey) == CELL_MODULE) {
                return 1;
            }
        }
        return 0;
    }
    /* A convex transition: through one cardinal cell, around the other. */
    return (cell_at(w, x + dx, y) == CELL_EMPTY && cell_at(w, x, y + dy) == CELL_MODULE)
        || (cell_at(w, x, y + dy) == CELL_EMPTY && cell_at(w, x + dx, y) == CELL_MODULE);
}

/* Whether the modules other than `skip` are one 4-connected group. */
static int connected_without(const struct world *w, int skip)
{
    int queue[MAX_MODULES];
    unsigned char seen[MAX_MODULES] = {0};
    int head = 0;
    int tail = 0;
    int start = skip == 0 ? 1 : 0;
    if (w->n <= 2) {
        return 1;
    }
    queue[tail++] = start;
    seen[start] = 1;
    seen[skip] = 1;
    while (head < tail) {
        int m = queue[head++];
        int d;
        for (d = 1; d <= 7; d += 2) { /* N, E, S, W */
            int x = w->x[m] + DX[d];
            int y = w->y[m] + DY[d];
            if (inside(x, y) && w->grid[y][x + X0]) {
                int o = w->grid[y][x + X0] - 1;
                if (!seen[o]) {
                    seen[o] = 1;
                    queue[tail++] = o;
                }
            }
        }
    }
    return tail == w->n - 1;
}

/* The motors: the move when the world allows it. */
static int act(void *ctx, lrc_label label)
{
    struct world *w = ctx;
    int m = w->mover;
    int x = w->x[m];
    int y = w->y[m];
    int tx = x + DX[label];
    int ty = y + DY[label];
    if (!locally_legal(w, x, y, label)) {
        return 0;
    }
    if (!connected_without(w, m)) {
        printf("{\"step\":%lu,\"from\":[%d,%d],\"to\":[%d,%d],\"dir\":\"%s\",\"disconnects\":true}\n",
               w->moves + 1, x, y, tx, ty, NAME[label]);
        w->disconnects = 1;
        return 0;
    }
    if (!inside(tx, ty)) {
        fprintf(stderr, "c-controller: the robot left the world's %dx%d grid\n", WIDTH, HEIGHT);
        exit(2);
    }
    w->grid[y][x + X0] = 0;
    w->grid[ty][tx + X0] = (unsigned char)(m + 1);
    w->x[m] = tx;
    w->y[m] = ty;
    w->moves++;
    printf("{\"step\":%lu,\"from\":[%d,%d],\"to\":[%d,%d],\"dir\":\"%s\"}\n",
           w->moves, x, y, tx, ty, NAME[label]);
    return 1;
}

static long sum_x(const struct world *w)
{
    long s = 0;
    int m;
    for (m = 0; m < w->n; m++) {
        s += w->x[m];
    }
    return s;
}

/* Ids sorted by x, then y, of their positions now: a round's order. */
static void round_order(const struct world *w, int *order)
{
    int i;
    for (i = 0; i < w->n; i++) {
        int j = i;
        order[i] = i;
        while (j > 0 && (w->x[order[j - 1]] > w->x[i]
                         || (w->x[order[j - 1]] == w->x[i] && w->y[order[j - 1]] > w->y[i]))) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
}

int main(int argc, char **argv)
{
    static struct world w; /* large: not on the stack */
    struct module_io io;
    int order[MAX_MODULES];
    int rows = 3;
    int cols = 3;
    int r;
    int c;
    long start;
    unsigned long rounds = 0;
    unsigned long budget;
    const char *outcome = NULL;
    if (argc == 3) {
        rows = atoi(argv[1]);
        cols = atoi(argv[2]);
    }
    if (argc == 2 || argc > 3 || rows < 1 || rows > 8 || cols < 1 || cols > 8) {
        fprintf(stderr, "usage: c-controller [ROWS COLS] (each 1..8)\n");
        return 2;
    }
    for (c = 0; c < cols; c++) {
        for (r = 0; r < rows; r++) {
            w.x[w.n] = c;
            w.y[w.n] = r;
            w.grid[r][c + X0] = (unsigned char)(w.n + 1);
            w.n++;
        }
    }
    io.sense = sense;
    io.act = act;
    io.ctx = &w;
    start = sum_x(&w);
    budget = 100ul * (unsigned long)w.n < 1000ul ? 1000ul : 100ul * (unsigned long)w.n;
    while (outcome == NULL) {
        unsigned long before = w.moves;
        int i;
        rounds++;
        round_order(&w, order);
        for (i = 0; i < w.n && outcome == NULL; i++) {
            lrc_label decided;
            w.mover = order[i];
            switch (module_step(&io, &decided)) {
            case TURN_SENSOR_FAULT:
                fprintf(stderr, "c-controller: a sensor fault\n");
                return 2;
            case TURN_BLOCKED:
                if (w.disconnects) {
                    outcome = "disconnected";
                }
                break;
            case TURN_MOVED:
                if (sum_x(&w) - start >= (long)GOAL * w.n) {
                    outcome = "success";
                } else if (w.moves >= budget) {
                    outcome = "timeout";
                }
                break;
            case TURN_STAYED:
                break;
            }
        }
        if (outcome == NULL && w.moves == before) {
            outcome = "stuck";
        }
    }
    printf("{\"outcome\":\"%s\",\"moves\":%lu,\"rounds\":%lu}\n", outcome, w.moves, rounds);
    return 0;
}
