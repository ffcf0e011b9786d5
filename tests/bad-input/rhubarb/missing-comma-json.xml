<PHONEME time="0" rhubarb="missing-comma.json"/>
