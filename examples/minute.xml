<!-- A one-minute take for the render speed figure (docs/performance.md):
     the paragraph of examples/paragraph.xml spoken from 0.5 s (about 39 s),
     a smile under it, then surprise, sadness and gaze and head movements to 60 s. -->
<CONFIG tick_hz="100"/>
<PHONEME time="0.5" text="The quick brown fox jumps over the lazy dog while the farmer watches from the porch. Every morning, before the sun rises above the hills, he walks to the barn and feeds the animals. The cows wait patiently, the pigs make a terrible noise, and the old horse simply stands there, looking at him with wise brown eyes. After breakfast he repairs the fences, checks the water pumps, and sometimes drives into town to buy supplies. In the evening, when the work is done, he sits on the porch again and watches the fox, which has become something like a friend."/>
<EMOTIONDISPLAY time="0" duration="40" onset="1" offset="1" Happiness="0.6"/>
<EMOTIONDISPLAY time="40" duration="10" onset="0.5" offset="1" Surprise="0.8"/>
<EMOTIONDISPLAY time="50" duration="10" onset="1" offset="1" Sadness="0.7"/>
<MOVEMENT channel="gaze" time="42" duration="4" onset="0.2" offset="0.3" eye_yaw="0.5" eye_pitch="0.2"/>
<MOVEMENT channel="head" time="44" duration="6" onset="0.8" offset="0.8" head_yaw="-0.3" head_pitch="0.1"/>
<MOVEMENT channel="gaze" time="52" duration="5" onset="0.3" offset="0.3" eye_yaw="-0.4" eye_pitch="-0.3"/>
