<GAZE time="0.5s" duration="1" yaw="0.3"/>
