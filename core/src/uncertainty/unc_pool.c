/* unc_pool.c — independent tasks of the uncertainty stage on the run's
 * threads (C11 threads): each thread takes the next task not yet taken
 * until none is left, the calling thread among them. Each task writes its
 * own outputs only, so what the tasks make does not depend on which thread
 * ran which or in what order (the same bits on any number of threads).
 * Used for the work of a run that is not its band's samples: the smoothing
 * bias's analyses and the workspace hulls (monte_carlo.c), which before
 * ran on one thread while the other waited.
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <stdatomic.h>
#include <threads.h>

typedef struct {
  const AdUncTask *tasks;
  int n;
  atomic_int next;
} Pool;

static int worker(void *arg)
{
  Pool *p = arg;
  for (int j = atomic_fetch_add(&p->next, 1); j < p->n; j = atomic_fetch_add(&p->next, 1))
    p->tasks[j].run(p->tasks[j].arg, p->tasks[j].j);
  return 0;
}

void ad_unc_pool_run(const AdUncTask *tasks, int n, int n_threads)
{
  Pool p;
  p.tasks = tasks;
  p.n = n;
  atomic_init(&p.next, 0);
  if (n_threads > n)
    n_threads = n;
  if (n_threads > AD_UNC_POOL_THREADS)
    n_threads = AD_UNC_POOL_THREADS;
  thrd_t th[AD_UNC_POOL_THREADS];
  int started[AD_UNC_POOL_THREADS] = {0};
  /* A thread that cannot be started leaves its tasks to the others. */
  for (int t = 1; t < n_threads; t++)
    started[t] = thrd_create(&th[t], worker, &p) == thrd_success;
  worker(&p);
  for (int t = 1; t < n_threads; t++)
    if (started[t])
      thrd_join(th[t], NULL);
}
