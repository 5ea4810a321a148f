/* cli-synth.h — private to `armdyn-cli synth`: its --video part
 * (cmd-synth-video.c). */
#ifndef ARMDYN_CLI_SYNTH_H
#define ARMDYN_CLI_SYNTH_H

#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_trial.h"

/* Writes DIR's videos, their truth CSVs and videos.csv; prints a line.
 * Returns the exit status (0, or 1 after an error message). */
int ad_cli_synth_videos(const char *cmd, const char *dir, const AdVlabTrial *trial,
                        const AdVlabCamera cams[2], unsigned long long seed);

#endif
