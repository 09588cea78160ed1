obstacles:
  - name: rock
    mesh: {file: ../meshes/rock.stl}
