/* cmd-demo.c — `armdyn-cli demo`: a short worked example.
 * (Filled in by the core-dynamics work: the paper's lift-and-lower
 * movement through the forward kinematics and eq. 30.) */
#include "cli.h"

#include <stdio.h>

int ad_cli_demo(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  (void)argc;
  (void)argv;
  printf("ArmDyn demo: the inverse-dynamics engine is being built.\n");
  return 0;
}
