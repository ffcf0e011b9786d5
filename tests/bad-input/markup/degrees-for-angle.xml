<GAZE time="0" duration="1" yaw="30"/>
