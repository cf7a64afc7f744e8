<?xml version="1.0"?>

<robot name="scara">
	<link name="base_link">
		<visual>
			<origin xyz="-0.055 -0.06 0"/>
			<geometry>
				<mesh filename="package://scara_robot/meshes/base.STL" scale="0.001 0.001 0.001"/>
			</geometry>
			<material name="White">
				<color rgba="1.0 1.0 1.0 1.0"/>
			</material>
		</visual>

	</link>
	
	<joint name="base_to_link1" type="revolute">
		<parent link="base_link"/>
		<child link="link1"/>
		<axis xyz="0 0 1"/>
		<limit effort="1000.0" lower="-2.094395" upper="2.094395" velocity="0.02"/>
		<origin xyz="0 0 0.238"/>
	</joint>
	
	<link name="link1">
		<visual>
			<origin xyz="-0.3 -0.05 -0.2"/>
			<geometry>
				<mesh filename="package://scara_robot/meshes/link1.STL" scale="0.001 0.001 0.001"/>
			</geometry>
			<material name="White"/>
		</visual>

	</link>
	
	<joint name="link1_to_link2" type="revolute">
		<parent link="link1"/>
		<child link="link2"/>
		<limit effort="1000.0" lower="-2.268928" upper="2.268928" velocity="0.02"/>
		<axis xyz="0 0 1"/>
		<origin xyz="-0.25 0 0.088"/>
	</joint>
	
	<link name="link2">
		<visual>
			<origin xyz="-0.21 -0.0629248 0"/>
			<geometry>
				<mesh filename="package://scara_robot/meshes/link2.STL" scale="0.001 0.001 0.001"/>
			</geometry>
			<material name="White"/>
		</visual>
	</link>
	
	<joint name="link2_to_link3" type="prismatic">
		<parent link="link2"/>
		<child link="link3"/>
		<limit effort="1000.0" lower="-0.15" upper="0.0" velocity="0.0002"/>
		<axis xyz="0 0 1"/>
		<origin xyz="-0.15 0 0.0"/>
	</joint>
	
	<link name="link3">
		<visual>
			<origin xyz="-0.02 -0.0125 -0.047728"/>
			<geometry>
				<mesh filename="package://scara_robot/meshes/link3.STL" scale="0.001 0.001 0.001"/>
			</geometry>
			<material name="White"/>
		</visual>

	</link>
	
	<joint name="link3_to_link4" type="continuous">
		<origin xyz="0 0 -0.047728"/>
		<parent link="link3"/>
		<child link="link4"/>
		<axis xyz="0 0 1"/>
	</joint>
	
	<link name="link4">
		<visual>
			<origin xyz="-0.03 -0.02 -0.13646"/>
			<geometry>
				<mesh filename="package://scara_robot/meshes/link4.STL" scale="0.001 0.001 0.001"/>
			</geometry>
			<material name="White"/>
		</visual>

	</link>
</robot>
