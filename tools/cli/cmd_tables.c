/* tools/cli/cmd_tables.c - `mvg tables`: the paper-table reproductions of
 * tools/hartley_tables.c (compiled into this program with its main renamed). */
#include "cli.h"

int hartley_tables_main(int argc, char **argv);

int cmd_tables(int argc, char **argv)
{
    return hartley_tables_main(argc, argv);
}
