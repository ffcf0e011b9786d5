<PHONEME time="0" rhubarb="reversed-cue.json"/>
