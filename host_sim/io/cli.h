/* Command-line helpers shared by the host tools. */
#ifndef HOST_SIM_CLI_H
#define HOST_SIM_CLI_H

/* Exit status of a usage error (every host tool). */
#define CLI_EXIT_USAGE 2

/* Report a usage error on stderr as "PROG: MESSAGE\n(try PROG --help)\n",
 * MESSAGE being printf(fmt, ...); returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *prog, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif
