# FCL's classic environment/robot pair (../shared/models/fcl_env_rob, BSD-3-Clause), as a
# scene: env.obj fixed, rob.obj moving in six joints. Needs ../shared beside the repository.
#   build/cli/adcc scene info --scene examples/fcl_env_rob/scene.yaml
name: fcl_env_rob
reference_length: 1000
robots:
  - name: rob
    urdf: rob_free_flyer.urdf
obstacles:
  - name: env
    mesh: {file: ../../../shared/models/fcl_env_rob/env.obj}
