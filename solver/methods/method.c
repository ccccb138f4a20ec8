/* method.c: the method table (rl_method.h).  The root and parametric tables
 * hold the implementations; this table pairs them under one name. */
#include "rl_method.h"

#include <stdio.h>
#include <string.h>

static const rl_method m_march = {"march", &rl_root_march, NULL};
static const rl_method m_bisect = {"bisect", &rl_root_bisect, NULL};
static const rl_method m_interval = {"interval", &rl_root_interval, &rl_param_interval};
static const rl_method m_newton = {"newton", NULL, &rl_param_newton};
static const rl_method m_gradient = {"gradient", NULL, &rl_param_gradient};

const rl_method *const rl_methods[] = {&m_march, &m_bisect, &m_interval, &m_newton, &m_gradient, NULL};

const rl_method *rl_method_find(const char *name)
{
    for (int i = 0; name && rl_methods[i]; i++)
        if (!strcmp(rl_methods[i]->name, name))
            return rl_methods[i];
    return NULL;
}

const rl_method *rl_method_default(void)
{
    return &m_interval;
}

bool rl_method_solves(const rl_method *m, rl_family f)
{
    return m && ((f == RL_FAMILY_ROOT && m->root) || (f == RL_FAMILY_PARAM && m->param));
}

static const char *names(int family, char *buf, size_t n)
{
    size_t used = 0;
    int count = 0, total = 0;
    for (int i = 0; rl_methods[i]; i++)
        total += family < 0 || rl_method_solves(rl_methods[i], (rl_family)family);
    if (n)
        buf[0] = 0;
    for (int i = 0; rl_methods[i]; i++) {
        if (family >= 0 && !rl_method_solves(rl_methods[i], (rl_family)family))
            continue;
        const char *sep = count == 0 ? "" : family >= 0 && count == total - 1 ? " or " : ", ";
        int w = snprintf(used < n ? buf + used : NULL, used < n ? n - used : 0, "%s%s", sep, rl_methods[i]->name);
        used += w > 0 ? (size_t)w : 0;
        count++;
    }
    return buf;
}

const char *rl_method_names(char *buf, size_t n)
{
    return names(-1, buf, n);
}

const char *rl_method_names_for(rl_family f, char *buf, size_t n)
{
    return names((int)f, buf, n);
}
