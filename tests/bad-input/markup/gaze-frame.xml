<CONFIG gaze_frame="eyes"/>
<GAZE time="0" duration="1" yaw="0.3"/>
