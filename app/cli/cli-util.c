/* cli-util.c — error printing and option parsing shared by the commands. */
#include "cli.h"

#include <stdarg.h>
#include <stdio.h>

void ad_cli_error(const char *command, const char *fmt, ...)
{
  va_list ap;
  fprintf(stderr, "armdyn-cli %s: ", command);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

const char *ad_cli_value(const char *command, int argc, char **argv, int *i)
{
  if (*i + 1 >= argc) {
    ad_cli_error(command, "option %s needs a value", argv[*i]);
    return NULL;
  }
  (*i)++;
  return argv[*i];
}
