<PHONEME time="0" voice="en-us"/>
