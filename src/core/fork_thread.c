/* Forking from a thread of its own (fork_thread.h): the one copy of what
 * the forecast reader's guard and GMT's figures both do before a child.
 * SPDX-License-Identifier: MIT */
#include "fork_thread.h"

#include <errno.h>
#include <pthread.h>
#include <unistd.h>

typedef struct fork_job {
    void (*child)(void *arg);
    void *arg;
    pid_t pid;
    int fork_errno;
} fork_job;

static void *fork_main(void *arg)
{
    fork_job *j = arg;
    pid_t pid = fork();
    if (pid == 0) {
        j->child(j->arg); /* does not return */
        _exit(127);
    }
    j->pid = pid;
    j->fork_errno = pid < 0 ? errno : 0;
    return NULL;
}

pid_t zm_fork_from_thread(void (*child)(void *arg), void *arg, int *err_no)
{
    fork_job j = {child, arg, -1, 0};
    pthread_t th;
    int e = pthread_create(&th, NULL, fork_main, &j);
    if (e == 0)
        pthread_join(th, NULL);
    *err_no = e ? e : j.fork_errno;
    return e ? -1 : j.pid;
}
