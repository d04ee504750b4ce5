# Artisan scene file, format described in docs/scene-format.md
format: artisan-scene
version: 1
name: iodox
description: IODOX-like process cell, 3 stories of 2.4384 m, 4.2672 m x 4.2672 m, generated with seed 13
sensor_poses:
  - {name: southwest, xyz: [-4, -5, 4.023360000000001], rpy: [0, 0.07759947842909562, 0.8606297638754882]}
  - {name: west, xyz: [-6.5, 2.1336, 2.56032], rpy: [0, -0.08452753845390093, 0]}
  - {name: southeast-high, xyz: [7.7672, -4.5, 6.583680000000001], rpy: [0, 0.3616101677090903, 2.2748561474537436]}
objects:
  - {name: floor, role: floor, material: {albedo: 0.3, color: [0.5, 0.5, 0.48]}, pose: {xyz: [2.1336, 2.1336, 0]}, shape: {type: plane_patch, size: [8.267199999999999, 8.267199999999999]}}
  - group: frame
    objects:
      - group: columns
        objects:
          - group: column-1
            objects:
              - {name: column-1-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [-0.0960755, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-1-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0.0960755, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-1-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.007238999999999999, 0.18110199999999999]}}
          - group: column-2
            objects:
              - {name: column-2-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.1711244999999995, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-2-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.3632755, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-2-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 0, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.007238999999999999, 0.18110199999999999]}}
          - group: column-3
            objects:
              - {name: column-3-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.1711244999999995, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-3-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.3632755, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-3-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.007238999999999999, 0.18110199999999999]}}
          - group: column-4
            objects:
              - {name: column-4-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [-0.0960755, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-4-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0.0960755, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.203073, 0.011049]}}
              - {name: column-4-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 4.2672, 3.6576000000000004], rpy: [0, -1.5707963267948966, -3.141592653589793]}, shape: {type: box, size: [7.315200000000001, 0.007238999999999999, 0.18110199999999999]}}
      - group: level-1
        objects:
          - group: beam-1-south
            objects:
              - {name: beam-1-south-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 2.235835]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-1-south-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 2.434209]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-1-south-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 2.335022]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-1-north
            objects:
              - {name: beam-1-north-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 2.235835]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-1-north-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 2.434209]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-1-north-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 2.335022]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-1-west
            objects:
              - {name: beam-1-west-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 2.235835], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-1-west-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 2.434209], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-1-west-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 2.335022], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
          - group: beam-1-east
            objects:
              - {name: beam-1-east-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 2.235835], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-1-east-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 2.434209], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-1-east-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 2.335022], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
      - group: level-2
        objects:
          - group: beam-2-south
            objects:
              - {name: beam-2-south-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 4.674235]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-2-south-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 4.872609]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-2-south-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 4.773422]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-2-north
            objects:
              - {name: beam-2-north-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 4.674235]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-2-north-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 4.872609]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-2-north-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 4.773422]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-2-west
            objects:
              - {name: beam-2-west-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 4.674235], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-2-west-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 4.872609], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-2-west-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 4.773422], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
          - group: beam-2-east
            objects:
              - {name: beam-2-east-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 4.674235], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-2-east-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 4.872609], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-2-east-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 4.773422], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
      - group: level-3
        objects:
          - group: beam-3-south
            objects:
              - {name: beam-3-south-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 7.112635000000001]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-3-south-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 7.311009]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-3-south-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 0, 7.211822000000001]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-3-north
            objects:
              - {name: beam-3-north-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 7.112635000000001]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-3-north-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 7.311009]}, shape: {type: box, size: [4.063999999999999, 0.13335, 0.008382]}}
              - {name: beam-3-north-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [2.1336, 4.2672, 7.211822000000001]}, shape: {type: box, size: [4.063999999999999, 0.005842, 0.189992]}}
          - group: beam-3-west
            objects:
              - {name: beam-3-west-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 7.112635000000001], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-3-west-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 7.311009], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-3-west-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [0, 2.1336, 7.211822000000001], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
          - group: beam-3-east
            objects:
              - {name: beam-3-east-flange-a, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 7.112635000000001], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-3-east-flange-b, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 7.311009], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.13335, 0.008382]}}
              - {name: beam-3-east-web, role: structure, material: {albedo: 0.45, color: [0.85, 0.62, 0.1]}, pose: {xyz: [4.2672, 2.1336, 7.211822000000001], rpy: [0, 0, 1.5707963267948966]}, shape: {type: box, size: [4.064127, 0.005842, 0.189992]}}
  - group: equipment
    objects:
      - group: tank-1
        objects:
          - {name: tank-1, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 2.98704, 0.9604770976693185]}, shape: {type: cylinder, radius: 0.49041018473415054, length: 1.920954195338637}}
          - {name: tank-1-nozzle-1, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.6982168881903164, 2.98704, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.08001, length: 0.03401859308766886}}
          - {name: tank-1-nozzle-2, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 3.491153183490553, 1.2], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.04413, length: 0.03259400248719402}}
          - {name: tank-1-nozzle-3, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 2.98704, 1.934954195338637]}, shape: {type: cylinder, radius: 0.13715999999999998, length: 0.03200000000000003}}
          - {name: tank-1-nozzle-4, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.6975554979399758, 2.98704, 0.9], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.10287, length: 0.03534137358834988}}
          - {name: tank-1-nozzle-5, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 2.4827720368269146, 1.6], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0367005, length: 0.032284443122129414}}
          - {name: tank-1-nozzle-6, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.6992056283756622, 2.98704, 1.4], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.02635, length: 0.032041112716977294}}
          - {name: tank-1-nozzle-7, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 2.482634954193908, 1], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.023175, length: 0.032010277856116875}}
      - group: pump-1
        objects:
          - {name: pump-1-base, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [3.0016960000000004, 1.109472, 0.06]}, shape: {type: box, size: [1, 0.4, 0.12]}}
          - {name: pump-1-motor, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [3.201696, 1.109472, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.15, length: 0.5}}
          - {name: pump-1-motor-foot, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [3.201696, 1.109472, 0.165]}, shape: {type: box, size: [0.3, 0.24, 0.09]}}
          - {name: pump-1-coupling, role: pump, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.866696, 1.109472, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.05, length: 0.16999999999999993}}
          - {name: pump-1-casing, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [2.6816960000000005, 1.109472, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.2, length: 0.19999999999999973}}
          - {name: pump-1-pedestal, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [2.681696, 1.109472, 0.14]}, shape: {type: box, size: [0.16, 0.2, 0.16]}}
          - {name: pump-1-suction-flange, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [2.5666960000000003, 1.109472, 0.36], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.07444999999999999, length: 0.04999999999999982}}
          - {name: pump-1-discharge-flange, role: pump, material: {albedo: 0.3, color: [0.15, 0.3, 0.7]}, pose: {xyz: [2.681696, 1.109472, 0.5750000000000001]}, shape: {type: cylinder, radius: 0.060162499999999994, length: 0.07000000000000006}}
      - group: tank-2
        objects:
          - {name: tank-2, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.98704, 2.98704, 3.1027462533025982]}, shape: {type: cylinder, radius: 0.40920744229258843, length: 1.2651925066051954}}
          - {name: tank-2-nozzle-1, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.98704, 2.564389130857592, 2.87015], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0542925, length: 0.03311314630036044}}
          - {name: tank-2-nozzle-2, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.98704, 2.98704, 3.7493425066051955]}, shape: {type: cylinder, radius: 0.18288, length: 0.031999999999999584}}
          - {name: tank-2-nozzle-3, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.565837779150696, 2.98704, 2.7201500000000003], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.10287, length: 0.036010442886568406}}
          - {name: tank-2-nozzle-4, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.98704, 3.4100769768358905, 3.4701500000000003], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0367005, length: 0.03234093091339485}}
          - {name: tank-2-nozzle-5, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [2.5638571937010184, 2.98704, 3.6701500000000005], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.02635, length: 0.03204927198721341}}
      - group: tank-3
        objects:
          - {name: tank-3, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 1.194816, 5.483725418851168]}, shape: {type: cylinder, radius: 0.3534451874245467, length: 1.1503508377023355}}
          - {name: tank-3-nozzle-1, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.5548023970737521, 1.194816, 5.40855], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.18288, length: 0.0469175807015898}}
          - {name: tank-3-nozzle-2, role: tank, material: {albedo: 0.7, color: [0.9, 0.9, 0.88]}, pose: {xyz: [1.194816, 1.194816, 4.89455], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.13715999999999998, length: 0.03200000000000003}}
      - group: control-box-1
        objects:
          - {name: control-box-1, role: control_box, material: {albedo: 0.55, color: [0.7, 0.72, 0.7]}, pose: {xyz: [4.0656, 0, 1.4]}, shape: {type: box, size: [0.2, 0.5, 0.6]}}
      - group: control-box-2
        objects:
          - {name: control-box-2, role: control_box, material: {albedo: 0.55, color: [0.7, 0.72, 0.7]}, pose: {xyz: [0.2016, 4.2672, 3.7384000000000004]}, shape: {type: box, size: [0.2, 0.5, 0.6]}}
  - group: pipes
    objects:
      - group: line-1
        objects:
          - {name: line-1-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7282168881903162, 2.98704, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.044449999999999996, length: 0.09401859308766869}}
          - {name: line-1-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7752261847341506, 2.85369, 0.36], rpy: [3.141592653589793, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.13335, minor_radius: 0.044449999999999996, sweep: 1.5707963267948966}}
          - {name: line-1-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.36], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.044449999999999996, length: 1.6108679999999997}}
          - {name: line-1-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.0419261847341508, 1.242822, 0.36], rpy: [0, 0, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.13335, minor_radius: 0.044449999999999996, sweep: 1.5707963267948966}}
          - {name: line-1-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.3168110923670753, 1.109472, 0.36], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.044449999999999996, length: 0.5497698152658494}}
      - group: line-2
        objects:
          - {name: line-2-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.681696, 1.109472, 0.6050000000000001]}, shape: {type: cylinder, radius: 0.0301625, length: 0.13000000000000012}}
          - {name: line-2-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.7721835, 1.109472, 0.6700000000000002], rpy: [1.5707963267948966, 0, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.0904875, minor_radius: 0.0301625, sweep: 1.5707963267948966}}
          - {name: line-2-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.834368, 1.109472, 0.7604875000000001], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.0301625, length: 0.12436899999999973}}
          - {name: line-2-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.8965525, 1.109472, 0.850975], rpy: [0, 1.5707963267948966, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.0904875, minor_radius: 0.0301625, sweep: 1.5707963267948966}}
          - {name: line-2-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 1.109472, 1.81531875]}, shape: {type: cylinder, radius: 0.0301625, length: 1.9286875}}
          - {name: line-2-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 1.1999595, 2.7796625], rpy: [1.5707963267948966, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.0904875, minor_radius: 0.0301625, sweep: 1.5707963267948966}}
          - {name: line-2-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 1.890452602003886, 2.87015], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0301625, length: 1.3809862040077723}}
          - group: tee
            objects:
              - {name: line-3-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.9319587499999997, 1.109472, 1.5260156249999999], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.02413, length: 0.11016249999999994}}
              - {name: line-3-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.8768775, 1.181862, 1.5260156249999999], rpy: [3.141592653589793, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.07239, minor_radius: 0.02413, sweep: 1.5707963267948966}}
              - {name: line-3-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.8044875, 2.374656092367075, 1.5260156249999999], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.02413, length: 2.38558818473415}}
              - {name: line-3-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.8044875, 3.56745018473415, 1.453625625], rpy: [0, -1.5707963267948966, 0]}, shape: {type: torus_segment, major_radius: 0.07239, minor_radius: 0.02413, sweep: 1.5707963267948966}}
              - {name: line-3-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.8044875, 3.63984018473415, 1.3630078124999998], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.02413, length: 0.181235625}}
              - {name: line-3-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.7320975, 3.63984018473415, 1.27239], rpy: [-1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.07239, minor_radius: 0.02413, sweep: 1.5707963267948966}}
              - {name: line-3-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.99965175, 3.63984018473415, 1.2], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.02413, length: 1.4648915}}
              - {name: line-3-elbow-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.267206, 3.56745018473415, 1.2], rpy: [0, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.07239, minor_radius: 0.02413, sweep: 1.5707963267948966}}
              - {name: line-3-pipe-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.194816, 3.5211531834905534, 1.2], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.02413, length: 0.09259400248719407}}
      - group: line-4
        objects:
          - {name: line-4-pipe-1, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [2.98704, 2.98704, 4.418546253302598]}, shape: {type: cylinder, radius: 0.1016, length: 1.3704074933948038}}
          - {name: line-4-elbow-1, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [2.68224, 2.98704, 5.10375], rpy: [1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.30479999999999996, minor_radius: 0.1016, sweep: 1.5707963267948966}}
          - {name: line-4-pipe-2, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [2.4650505937122738, 2.98704, 5.40855], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.1016, length: 0.4343788125754533}}
          - {name: line-4-elbow-2, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [2.247861187424547, 2.68224, 5.40855], rpy: [0, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.30479999999999996, minor_radius: 0.1016, sweep: 1.5707963267948966}}
          - {name: line-4-pipe-3, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.943061187424547, 2.090928, 5.40855], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.1016, length: 1.1826240000000001}}
          - {name: line-4-elbow-3, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.638261187424547, 1.499616, 5.40855], rpy: [3.141592653589793, 0, 0]}, shape: {type: torus_segment, major_radius: 0.30479999999999996, minor_radius: 0.1016, sweep: 1.5707963267948966}}
          - {name: line-4-pipe-4, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.584802397073752, 1.194816, 5.40855], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.1016, length: 0.10691758070158985}}
      - group: line-5
        objects:
          - {name: line-5-pipe-1, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.194816, 2.98704, 2.2933520976693185]}, shape: {type: cylinder, radius: 0.07619999999999999, length: 0.7487958046613632}}
          - {name: line-5-elbow-1, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.194816, 2.75844, 2.6677500000000003], rpy: [1.5707963267948966, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.22859999999999997, minor_radius: 0.07619999999999999, sweep: 1.5707963267948966}}
          - {name: line-5-pipe-2, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.194816, 2.090928, 2.8963500000000004], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.07619999999999999, length: 1.3350239999999998}}
          - {name: line-5-elbow-2, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.194816, 1.423416, 3.1249500000000006], rpy: [0, 1.5707963267948966, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.22859999999999997, minor_radius: 0.07619999999999999, sweep: 1.5707963267948966}}
          - {name: line-5-pipe-3, role: pipe, material: {albedo: 0.8, color: [0.82, 0.84, 0.86]}, pose: {xyz: [1.194816, 1.194816, 4.01775]}, shape: {type: cylinder, radius: 0.07619999999999999, length: 1.7855999999999992}}
      - group: line-6
        objects:
          - {name: line-6-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.535837779150696, 2.98704, 2.7201500000000003], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.05715, length: 0.09601044288656846}}
          - {name: line-6-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.487832557707412, 2.98704, 2.8916000000000004], rpy: [0, 1.5707963267948966, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.17145, minor_radius: 0.05715, sweep: 1.5707963267948966}}
          - {name: line-6-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.3163825577074117, 2.98704, 3.606522]}, shape: {type: cylinder, radius: 0.05715, length: 1.4298439999999992}}
          - {name: line-6-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.1449325577074116, 2.98704, 4.321444], rpy: [1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.17145, minor_radius: 0.05715, sweep: 1.5707963267948966}}
          - {name: line-6-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.1315293712207812, 2.98704, 4.492894], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.05715, length: 0.026806372973260828}}
          - {name: line-6-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.118126184734151, 2.98704, 4.321444], rpy: [0, -1.5707963267948966, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.17145, minor_radius: 0.05715, sweep: 1.5707963267948966}}
          - {name: line-6-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.9466761847341507, 2.98704, 2.696447], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.05715, length: 3.2499939999999996}}
          - {name: line-6-elbow-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7752261847341506, 2.98704, 1.07145], rpy: [-1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.17145, minor_radius: 0.05715, sweep: 1.5707963267948966}}
          - {name: line-6-pipe-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7275554979399756, 2.98704, 0.9], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.05715, length: 0.09534137358834971}}
      - group: line-7
        objects:
          - {name: line-7-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.194816, 2.4527720368269144, 1.6], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0167005, length: 0.09228444312212947}}
          - {name: line-7-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.194816, 2.4066298152658496, 1.6501015], rpy: [0, 1.5707963267948966, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.0501015, minor_radius: 0.0167005, sweep: 1.5707963267948966}}
          - {name: line-7-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.194816, 2.35652831526585, 1.8474717500000004]}, shape: {type: cylinder, radius: 0.0167005, length: 0.3947405000000004}}
          - {name: line-7-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.2449175000000001, 2.35652831526585, 2.0448420000000005], rpy: [1.5707963267948966, 0, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.0501015, minor_radius: 0.0167005, sweep: 1.5707963267948966}}
          - {name: line-7-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.090928, 2.35652831526585, 2.0949435000000003], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.0167005, length: 1.692021}}
          - {name: line-7-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.9369385, 2.4066298152658496, 2.0949435000000003], rpy: [0, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.0501015, minor_radius: 0.0167005, sweep: 1.5707963267948966}}
          - {name: line-7-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 2.9464386287792186, 2.0949435000000003], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0167005, length: 1.0796176270267384}}
          - {name: line-7-elbow-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 3.486247442292588, 2.145045], rpy: [0, 1.5707963267948966, 0]}, shape: {type: torus_segment, major_radius: 0.0501015, minor_radius: 0.0167005, sweep: 1.5707963267948966}}
          - {name: line-7-pipe-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 3.536348942292588, 2.7825467500000003]}, shape: {type: cylinder, radius: 0.0167005, length: 1.2750035000000004}}
          - {name: line-7-elbow-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 3.486247442292588, 3.4200485000000005], rpy: [1.5707963267948966, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.0501015, minor_radius: 0.0167005, sweep: 1.5707963267948966}}
          - {name: line-7-pipe-6, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.98704, 3.4400769768358908, 3.4701500000000003], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.0167005, length: 0.0923409309133949}}
      - group: line-8
        objects:
          - {name: line-8-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [4.0656, 0.1, 1.07], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.00635, length: 0.08000000000000007}}
          - {name: line-8-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [4.04655, 0.1, 1.03], rpy: [-1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-8-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.9299380923670753, 0.1, 1.01095], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.00635, length: 2.2332238152658492}}
          - {name: line-8-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.8133261847341509, 0.1, 1.03], rpy: [0, 1.5707963267948966, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-8-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7942761847341508, 0.1, 1.2054749999999999]}, shape: {type: cylinder, radius: 0.00635, length: 0.3509499999999999}}
          - {name: line-8-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7942761847341508, 0.11905, 1.38095], rpy: [1.5707963267948966, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-8-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7942761847341508, 1.54352, 1.4], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.00635, length: 2.84894}}
          - {name: line-8-elbow-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.7752261847341508, 2.96799, 1.4]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-8-pipe-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.729205628375662, 2.98704, 1.4], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.00635, length: 0.09204111271697735}}
      - group: line-9
        objects:
          - {name: line-9-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [4.0656, -0.1, 1.0597625000000002], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.003175, length: 0.10047500000000009}}
          - {name: line-9-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [4.056075, -0.1, 1.009525], rpy: [-1.5707963267948966, 0, 0]}, shape: {type: torus_segment, major_radius: 0.009524999999999999, minor_radius: 0.003175, sweep: 1.5707963267948966}}
          - {name: line-9-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.630208, -0.1, 1], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.003175, length: 2.8517339999999995}}
          - {name: line-9-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.204341, -0.090475, 1], rpy: [3.141592653589793, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.009524999999999999, minor_radius: 0.003175, sweep: 1.5707963267948966}}
          - {name: line-9-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.194816, 1.2040825465609832, 1], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.003175, length: 2.5891150931219666}}
      - group: line-10
        objects:
          - {name: line-10-pipe-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [0.2016, 4.1672, 3.4084000000000003], rpy: [3.141592653589793, 0, 0]}, shape: {type: cylinder, radius: 0.00635, length: 0.07999999999999963}}
          - {name: line-10-elbow-1, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [0.22065, 4.1672, 3.3684000000000003], rpy: [-1.5707963267948966, 0, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-10-pipe-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [1.335191278853706, 4.1672, 3.3493500000000003], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.00635, length: 2.229082557707412}}
          - {name: line-10-elbow-2, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.449732557707412, 4.14815, 3.3493500000000003], rpy: [3.141592653589793, 0, 1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-10-pipe-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.468782557707412, 3.57712, 3.3493500000000003], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.00635, length: 1.1420600000000003}}
          - {name: line-10-elbow-3, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.468782557707412, 3.00609, 3.3684000000000003], rpy: [0, 1.5707963267948966, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-10-pipe-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.468782557707412, 2.98704, 3.5097500000000004]}, shape: {type: cylinder, radius: 0.00635, length: 0.2827000000000002}}
          - {name: line-10-elbow-4, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.487832557707412, 2.98704, 3.6511000000000005], rpy: [1.5707963267948966, 0, -3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.019049999999999997, minor_radius: 0.00635, sweep: 1.5707963267948966}}
          - {name: line-10-pipe-5, role: pipe, material: {albedo: 0.35, color: [0.45, 0.5, 0.55]}, pose: {xyz: [2.5338571937010186, 2.98704, 3.6701500000000005], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.00635, length: 0.09204927198721347}}
  - group: valves
    objects:
      - group: valve-1
        objects:
          - {name: valve-1-body, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.36]}, shape: {type: sphere, radius: 0.075565}}
          - {name: valve-1-flange-a, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 2.1363209999999997, 0.36], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.08889999999999999, length: 0.025000000000000355}}
          - {name: valve-1-flange-b, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 1.9601909999999998, 0.36], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.08889999999999999, length: 0.02499999999999991}}
          - {name: valve-1-stem, role: valve, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.4727825]}, shape: {type: cylinder, radius: 0.012, length: 0.22556500000000002}}
          - {name: valve-1-handwheel, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.585565], rpy: [3.141592653589793, 0, 0]}, shape: {type: torus_segment, major_radius: 0.12445, minor_radius: 0.01, sweep: 6.283185307179586}}
          - {name: valve-1-spoke-1, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.585565], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.006, length: 0.2488999999999999}}
          - {name: valve-1-spoke-2, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [1.9085761847341507, 2.048256, 0.585565], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.006, length: 0.2488999999999999}}
      - group: valve-2
        objects:
          - {name: valve-2-body, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.98704, 1.109472, 1.81531875]}, shape: {type: sphere, radius: 0.051276249999999995}}
          - {name: valve-2-flange-a, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.98704, 1.109472, 1.7515425]}, shape: {type: cylinder, radius: 0.060325, length: 0.02499999999999991}}
          - {name: valve-2-flange-b, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.98704, 1.109472, 1.8790950000000002]}, shape: {type: cylinder, radius: 0.060325, length: 0.02499999999999991}}
          - {name: valve-2-stem, role: valve, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [3.087678125, 1.109472, 1.81531875], rpy: [0, 1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.012, length: 0.20127624999999982}}
          - {name: valve-2-handwheel, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [3.1883162499999997, 1.109472, 1.81531875], rpy: [1.5707963267948966, 0, -1.5707963267948966]}, shape: {type: torus_segment, major_radius: 0.1101625, minor_radius: 0.01, sweep: 6.283185307179586}}
          - {name: valve-2-spoke-1, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [3.1883162499999997, 1.109472, 1.81531875], rpy: [1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.006, length: 0.22032499999999988}}
          - {name: valve-2-spoke-2, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [3.1883162499999997, 1.109472, 1.81531875]}, shape: {type: cylinder, radius: 0.006, length: 0.22032499999999988}}
      - group: valve-3
        objects:
          - {name: valve-3-body, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.3746560923670748, 1.5260156249999999]}, shape: {type: sphere, radius: 0.04413}}
          - {name: valve-3-flange-a, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.3180260923670746, 1.5260156249999999], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.05413, length: 0.025000000000000355}}
          - {name: valve-3-flange-b, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.431286092367075, 1.5260156249999999], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.05413, length: 0.025000000000000355}}
          - {name: valve-3-stem, role: valve, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.8044875, 2.3746560923670748, 1.6230806249999998]}, shape: {type: cylinder, radius: 0.012, length: 0.1941299999999999}}
          - {name: valve-3-handwheel, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.3746560923670748, 1.7201456249999998], rpy: [3.141592653589793, 0, 3.141592653589793]}, shape: {type: torus_segment, major_radius: 0.10413, minor_radius: 0.01, sweep: 6.283185307179586}}
          - {name: valve-3-spoke-1, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.3746560923670748, 1.7201456249999998], rpy: [0, -1.5707963267948963, 0]}, shape: {type: cylinder, radius: 0.006, length: 0.2082600000000001}}
          - {name: valve-3-spoke-2, role: valve, material: {albedo: 0.3, color: [0.75, 0.12, 0.1]}, pose: {xyz: [2.8044875, 2.3746560923670748, 1.7201456249999998], rpy: [-1.5707963267948963, 0, 0]}, shape: {type: cylinder, radius: 0.006, length: 0.2082600000000001}}
  - group: supports
    objects:
      - {name: support-1, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.9085761847341507, 2.3704296, 0.157775]}, shape: {type: box, size: [0.05, 0.05, 0.31555]}}
      - {name: riser-clamp-2-a, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 1.0693095, 2.48015]}, shape: {type: box, size: [0.32065, 0.02, 0.02]}}
      - {name: riser-clamp-2-b, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 1.1496345000000001, 2.48015]}, shape: {type: box, size: [0.32065, 0.02, 0.02]}}
      - {name: support-3, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 1.890452602003886, 2.6550687500000003]}, shape: {type: box, size: [0.05, 0.05, 0.36983750000000004]}}
      - {name: support-4, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.8044875, 1.897538455420245, 1.9942728125]}, shape: {type: box, size: [0.016, 0.016, 0.8882543750000003]}}
      - {name: support-5, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.99965175, 3.63984018473415, 1.8312650000000001]}, shape: {type: box, size: [0.016, 0.016, 1.2142700000000002]}}
      - {name: riser-clamp-6-a, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 2.8754399999999998, 4.91855]}, shape: {type: box, size: [0.6063999999999999, 0.02, 0.02]}}
      - {name: riser-clamp-6-b, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 3.09864, 4.91855]}, shape: {type: box, size: [0.6063999999999999, 0.02, 0.02]}}
      - {name: support-7, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.943061187424547, 2.090928, 5.107749999999999]}, shape: {type: box, size: [0.05, 0.05, 0.39839999999999964]}}
      - {name: riser-clamp-8-a, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.194816, 2.90084, 2.48015]}, shape: {type: box, size: [0.5047999999999999, 0.02, 0.02]}}
      - {name: riser-clamp-8-b, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.194816, 3.0732399999999997, 2.48015]}, shape: {type: box, size: [0.5047999999999999, 0.02, 0.02]}}
      - {name: support-9, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.194816, 2.090928, 2.64515]}, shape: {type: box, size: [0.05, 0.05, 0.3500000000000001]}}
      - {name: riser-clamp-10-a, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.9466761847341507, 2.91989, 2.48015]}, shape: {type: box, size: [0.4286, 0.02, 0.02]}}
      - {name: riser-clamp-10-b, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.9466761847341507, 3.0541899999999997, 2.48015]}, shape: {type: box, size: [0.4286, 0.02, 0.02]}}
      - {name: support-11, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.090928, 2.35652831526585, 2.275022]}, shape: {type: box, size: [0.016, 0.016, 0.32675600000000005]}}
      - {name: riser-clamp-12-a, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 3.5096484422925878, 2.48015]}, shape: {type: box, size: [0.266802, 0.02, 0.02]}}
      - {name: riser-clamp-12-b, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.98704, 3.563049442292588, 2.48015]}, shape: {type: box, size: [0.266802, 0.02, 0.02]}}
      - {name: support-13, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.7942761847341508, 1.54352, 1.9223750000000002]}, shape: {type: box, size: [0.016, 0.016, 1.0320500000000001]}}
      - {name: support-14, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [1.194816, 1.2040825465609832, 1.7207875000000001]}, shape: {type: box, size: [0.016, 0.016, 1.4352250000000002]}}
      - {name: support-15, role: structure, material: {albedo: 0.35, color: [0.4, 0.4, 0.42]}, pose: {xyz: [2.468782557707412, 3.57712, 4.11625]}, shape: {type: box, size: [0.016, 0.016, 1.5211000000000001]}}
  - group: grating
    objects:
      - group: level-1
        objects:
          - {name: grating-1-bar-1, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.18359999999999999, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-2, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.3336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-3, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.4836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-4, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.6335999999999999, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-5, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.7836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-6, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.9336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-7, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.4383575, 1.0836, 2.454275]}, shape: {type: box, size: [2.876715, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-8, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.6822825, 1.0836, 2.454275]}, shape: {type: box, size: [1.169835, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-9, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.2336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-10, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.3836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-11, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.5335999999999999, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-12, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.6836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-13, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.8336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-14, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.9835999999999998, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-15, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-16, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.2836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-17, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.4336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-18, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.5835999999999997, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-19, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.7336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-20, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 2.8835999999999995, 2.454275]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-21, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.5897960923670755, 2.8835999999999995, 2.454275]}, shape: {type: box, size: [0.3851601847341508, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-22, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.1890880923670752, 2.8835999999999995, 2.454275]}, shape: {type: box, size: [2.1562238152658493, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-23, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 3.0336, 2.454275]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-24, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.5897960923670755, 3.0336, 2.454275]}, shape: {type: box, size: [0.3851601847341508, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-25, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.1890880923670752, 3.0336, 2.454275]}, shape: {type: box, size: [2.1562238152658493, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-26, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 3.1836, 2.454275]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-27, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.832208, 3.1836, 2.454275]}, shape: {type: box, size: [2.8699839999999996, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-28, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.3335999999999997, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-29, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.4518195, 3.4836, 2.454275]}, shape: {type: box, size: [2.903639, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-30, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.6688205, 3.4836, 2.454275]}, shape: {type: box, size: [1.1967590000000001, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-31, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.6335999999999995, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-32, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.7836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-33, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.9336, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-34, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 4.0836, 2.454275]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-1-bar-35, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.3336000000000001, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-36, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.9336000000000001, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-37, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.5336, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-38, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-39, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.7336, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-40, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.3336, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-1-bar-41, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.9335999999999998, 2.1336, 2.454275]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
      - group: level-2
        objects:
          - {name: grating-2-bar-1, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.18359999999999999, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-2, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.3336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-3, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.4836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-4, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.6335999999999999, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-5, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.7836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-6, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.9336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-7, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 1.0836, 4.8926750000000006]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-8, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.832208, 1.0836, 4.8926750000000006]}, shape: {type: box, size: [2.8699839999999996, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-9, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 1.2336, 4.8926750000000006]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-10, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.832208, 1.2336, 4.8926750000000006]}, shape: {type: box, size: [2.8699839999999996, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-11, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.4962080000000001, 1.3836, 4.8926750000000006]}, shape: {type: box, size: [0.9924160000000002, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-12, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.832208, 1.3836, 4.8926750000000006]}, shape: {type: box, size: [2.8699839999999996, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-13, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.5335999999999999, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-14, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.6836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-15, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.8336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-16, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.9835999999999998, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-17, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-18, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.2836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-19, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.4336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-20, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.5835999999999997, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-21, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.36692, 2.7336, 4.8926750000000006]}, shape: {type: box, size: [2.73384, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-22, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.75372, 2.7336, 4.8926750000000006]}, shape: {type: box, size: [1.0269599999999999, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-23, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.36692, 2.8835999999999995, 4.8926750000000006]}, shape: {type: box, size: [2.73384, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-24, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.75372, 2.8835999999999995, 4.8926750000000006]}, shape: {type: box, size: [1.0269599999999999, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-25, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.36692, 3.0336, 4.8926750000000006]}, shape: {type: box, size: [2.73384, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-26, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.75372, 3.0336, 4.8926750000000006]}, shape: {type: box, size: [1.0269599999999999, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-27, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.36692, 3.1836, 4.8926750000000006]}, shape: {type: box, size: [2.73384, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-28, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.75372, 3.1836, 4.8926750000000006]}, shape: {type: box, size: [1.0269599999999999, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-29, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.3335999999999997, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-30, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.4836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-31, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.6335999999999995, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-32, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.7836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-33, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.9336, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-34, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 4.0836, 4.8926750000000006]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-2-bar-35, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.3336000000000001, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-2-bar-36, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.9336000000000001, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-2-bar-37, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.5336, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-2-bar-38, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-2-bar-39, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.7336, 1.4276882499999999, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 2.6123035, 0.03175]}}
          - {name: grating-2-bar-40, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.7336, 3.6929517499999998, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 0.9054234999999995, 0.03175]}}
          - {name: grating-2-bar-41, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.3336, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-2-bar-42, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.9335999999999998, 2.1336, 4.8926750000000006]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
      - group: level-3
        objects:
          - {name: grating-3-bar-1, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.18359999999999999, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-2, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.3336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-3, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.4836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-4, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.6335999999999999, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-5, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.7836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-6, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 0.9336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-7, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.0836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-8, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.2336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-9, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.3836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-10, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.5335999999999999, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-11, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.6836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-12, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.8336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-13, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 1.9835999999999998, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-14, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-15, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.2836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-16, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.4336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-17, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.5835999999999997, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-18, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.7336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-19, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.8835999999999995, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-20, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.0336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-21, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.1836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-22, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.3335999999999997, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-23, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.4836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-24, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.6335999999999995, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-25, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.7836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-26, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 3.9336, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-27, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 4.0836, 7.331075000000001]}, shape: {type: box, size: [4.2672, 0.004762499999999999, 0.03175]}}
          - {name: grating-3-bar-28, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.3336000000000001, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-29, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [0.9336000000000001, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-30, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [1.5336, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-31, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.1336, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-32, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [2.7336, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-33, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.3336, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
          - {name: grating-3-bar-34, role: grating, material: {albedo: 0.4, color: [0.55, 0.57, 0.58]}, pose: {xyz: [3.9335999999999998, 2.1336, 7.331075000000001]}, shape: {type: box, size: [0.004762499999999999, 4.024126999999999, 0.03175]}}
