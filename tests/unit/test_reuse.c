/* One gx_solution reused across systems that shrink and grow, with and
   without release and friction (as the daemon's solver threads reuse theirs):
   every answer equals a fresh solution's, bit for bit. */
#include "testlib.h"

#include <string.h>

static void same_joint(const gx_joint_result *a, const gx_joint_result *b)
{
    assert_memory_equal(a->force, b->force, sizeof a->force);
    assert_memory_equal(a->moment, b->moment, sizeof a->moment);
    assert_memory_equal(a->friction_force, b->friction_force, sizeof a->friction_force);
    assert_memory_equal(a->friction_moment, b->friction_moment, sizeof a->friction_moment);
    assert_int_equal(a->state, b->state);
}

static void same_solution(const gx_solution *a, const gx_solution *b, size_t n)
{
    assert_int_equal(a->n_joints, b->n_joints);
    for (size_t j = 0; j < a->n_joints; j++) same_joint(&a->joints[j], &b->joints[j]);
    for (size_t i = 0; i < n; i++) assert_memory_equal(&a->accelerations.loads[i], &b->accelerations.loads[i], sizeof(gx_body_motion));
    assert_memory_equal(a->delta_z_by_body, b->delta_z_by_body, (n + 1) * sizeof(double));
    assert_int_equal(a->friction.n_history, b->friction.n_history);
    for (size_t k = 0; k < a->friction.n_history; k++)
        for (size_t j = 0; j < a->n_joints; j++)
            assert_memory_equal(&a->friction.history[k].joints[j], &b->friction.history[k].joints[j], sizeof(gx_history_joint));
    assert_int_equal(a->has_separation, b->has_separation);
    if (a->has_separation) {
        assert_int_equal(a->separation.n_released, b->separation.n_released);
        assert_int_equal(a->separation.n_joints_after, b->separation.n_joints_after);
        for (size_t j = 0; j < a->separation.n_joints_after; j++)
            same_joint(&a->separation.joints_after[j], &b->separation.joints_after[j]);
        for (size_t i = 0; i < n; i++)
            assert_memory_equal(&a->separation.accelerations_after.loads[i], &b->separation.accelerations_after.loads[i],
                                sizeof(gx_body_motion));
        for (size_t k = 0; k < a->separation.n_released; k++)
            assert_memory_equal(&a->separation.relative[k], &b->separation.relative[k], sizeof(gx_relative_pole));
    }
}

static void test_a_reused_solution_answers_like_a_fresh_one(void **state)
{
    (void)state;
    static const struct { size_t L; int release, friction; } seq[] = {
        {20, 0, 0}, {5, 1, 0}, {15, 1, 0}, {3, 0, 1}, {30, 1, 1}, {10, 0, 0}, {12, 1, 1}, {40, 0, 1}, {2, 1, 0}, {35, 1, 0},
    };
    gx_solution *reused = gx_solution_new();
    assert_non_null(reused);
    for (int round = 0; round < 3; round++)
        for (size_t k = 0; k < sizeof seq / sizeof *seq; k++) {
            tl_system_opts o;
            tl_system_opts_default(&o);
            if (seq[k].friction) o.p_friction = 0.8;
            gx_system_def def;
            tl_random_system(1000 + 17 * k + (uint64_t)round, seq[k].L, &o, &def);
            if (seq[k].release) def.options.release_all = 1;
            gx_error err;
            gx_system *sys = gx_system_new(&def, &err);
            if (!sys) fail_msg("system %zu: %s at %s", k, err.message, err.pointer);
            gx_solution *fresh = gx_solution_new();
            gx_code a = gx_solve(sys, reused, &err), b = gx_solve(sys, fresh, &err);
            assert_int_equal(a, b);
            if (a == GX_OK) same_solution(reused, fresh, seq[k].L);
            gx_solution_free(fresh);
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
    gx_solution_free(reused);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_a_reused_solution_answers_like_a_fresh_one)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
