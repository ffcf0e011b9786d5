<!-- Every channel, a non-default configuration (rate, priority, threshold,
     Dmin overrides, seed) and speech: for the Cortex-M4 cue player's hash
     comparison (tests/firmware/target/cue/CMakeLists.txt), where the cue must carry all of it. -->
<CONFIG tick_hz="50" seed="12345" threshold="0.02" priority="emotion,speech,head,gaze,manipulator,conversational"
        dmin_onset="0.2" dmin_offset="0.4" dmin_offset.masseter="0.6"/>
<MOVEMENT channel="manipulator" time="0.2" duration="1.5" onset="0.3" offset="0.4" corrugator_supercilii="0.7"/>
<MOVEMENT channel="conversational" time="0.5" duration="2" onset="0.2" offset="0.5" frontalis_medialis="0.8"/>
<MOVEMENT channel="emotion" time="0" duration="3" onset="0.5" offset="0.8" zygomatic_major="1" orbicularis_oculi_orbitalis="0.6"/>
<MOVEMENT channel="emotion" time="2.5" duration="2" onset="0.3" offset="0.6" triangularis="0.7" mentalis_l="0.4"/>
<MOVEMENT channel="gaze" time="0.8" duration="1.2" onset="0.05" offset="0.2" eye_yaw="-0.5" eye_pitch="0.2"/>
<MOVEMENT channel="head" time="1" duration="2" onset="0.4" offset="0.5" head_pitch="0.3" head_yaw="-0.2" head_roll="0.1"/>
<MOVEMENT channel="speech" time="3.2" duration="0.5" onset="0.1" offset="0.15" orbicularis_oris_funneler="0.9" masseter="0.2"/>
<PHONEME time="1.2" text="hello there"/>
