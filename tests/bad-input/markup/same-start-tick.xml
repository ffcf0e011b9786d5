<GAZE time="1" duration="1" yaw="0.3"/>
<GAZE time="1.001" duration="2" yaw="-0.3"/>
