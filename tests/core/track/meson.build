# core track tests: blobs, the tracker on rendered scenes, sync (suite core)
foreach name : ['blob', 'blob_fit', 'tracker', 'tracker_merge', 'tracker_still', 'tracker_stereo', 'tracker_reacquire', 'tracker_alone', 'tracker_carry', 'tracker_look', 'tracker_joint_centre', 'tracker_doubt', 'tracker_lone', 'tracker_hand_flip', 'tracker_unplaced', 'tracker_contest', 'sync']
  test('core-track-' + name,
    executable('test-core-track-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: name == 'tracker' ? ['core', 'quick-sanitizers'] : 'core', env: test_env, timeout: 600)
endforeach
# Suite quick-sanitizers (core-track-tracker, and tracker_pair, _joint and
# _confirm below): under the sanitizers scripts/test.sh runs them with
# ARMDYN_TRACK_QUICK=1, the scenes of the memory checkers (22 s of ASan CPU
# instead of 168 s); the normal build runs their whole matrices.

# both cameras tracked together from their images (≈ 12 s CPU: slow)
test('core-track-tracker_pair',
  executable('test-core-track-tracker_pair', 'test_tracker_pair.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: ['core', 'slow', 'quick-sanitizers'], env: test_env, timeout: 600)

# a segment lost in one camera or both found again (slow: 12 pair runs, ≈ 25 s CPU)
test('core-track-tracker_joint',
  executable('test-core-track-tracker_joint', 'test_tracker_joint.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: ['core', 'slow', 'quick-sanitizers'], env: test_env, timeout: 600)

# an UNCERTAIN position confirmed by both cameras and its segment (slow: 8 pair runs)
test('core-track-tracker_confirm',
  executable('test-core-track-tracker_confirm', 'test_tracker_confirm.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: ['core', 'slow', 'quick-sanitizers'], env: test_env, timeout: 600)
