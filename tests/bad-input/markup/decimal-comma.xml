<HEAD time="0" duration="1,5" yaw="0.2"/>
