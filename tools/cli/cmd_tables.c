/* tools/cli/cmd_tables.c - `mvg tables`: the paper-table reproductions of
 * tools/hartley_tables.c (compiled into this program with its main renamed). */
#include "cli.h"

#ifdef MVG_CLI_NO_TABLES
int cmd_tables(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "mvg tables: not built (tools/hartley_tables.c is not in this tree)\n");
    return CLI_USAGE;
}
#else
int hartley_tables_main(int argc, char **argv);

int cmd_tables(int argc, char **argv)
{
    return hartley_tables_main(argc, argv);
}
#endif
