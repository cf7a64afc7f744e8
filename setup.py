"""Install planar_kinematics as an ament_python package (colcon) or with pip."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'planar_kinematics'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'benchmarks', 'benchmarks.*']),
    # Said outright, the flat layout lets an editable install (make demo's pip install -e .)
    # be a plain .pth entry: setuptools then has no BuildBackendWarning to print.
    package_dir={'': '.'},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        # Measured connections (physics.connection_table), with their sources and licences.
        ('share/' + package_name + '/config/measured', glob('config/measured/*')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.xml')),
    ],
    # rclpy and the message packages come from the ROS installation (apt or the
    # ros-jazzy-* wheels the Makefile installs), so they are not named here.
    # rosbags and matplotlib serve the bag, plot and demo tools only.
    install_requires=['setuptools', 'numpy', 'PyYAML', 'rosbags', 'matplotlib', 'threadpoolctl',
                      'tqdm', 'urdfdom-py', 'scipy'],
    zip_safe=True,
    maintainer='planar_kinematics maintainers',
    maintainer_email='maintainers@planar-kinematics.example.org',
    description='Kinematics of planar articulated robots on SE(2), with a ROS 2 node.',
    license='BSD-3-Clause',
    # Test dependencies: requirements-test.txt (tests_require is deprecated in setuptools).
    # 'cluster': planar_kinematics_bag --scheduler (Dask); 'tables': --table / --format parquet.
    extras_require={'test': ['pytest'], 'cluster': ['dask', 'distributed'],
                    'tables': ['pyarrow']},
    entry_points={
        'console_scripts': [
            'kinematics_node = planar_kinematics.ros.node:main',
            'gait_driver = planar_kinematics.ros.gait_driver:main',
            'planar_kinematics_bag = planar_kinematics.offline.bag_tool:main',
            'planar_kinematics_plot = planar_kinematics.offline.plot_tool:main',
            'planar_kinematics_gait = planar_kinematics.offline.gait_tool:main',
        ],
    },
)
